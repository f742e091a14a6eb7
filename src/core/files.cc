#include "ambsynth/core/files.h"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "ambsynth/core/errors.h"

namespace ambsynth {

namespace fs = std::filesystem;

std::string TemporaryName(const std::string& path, const std::string& tag) {
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  return (dir / fmt::format(".{}.{}-{}", p.filename().string(), tag, static_cast<long>(getpid())))
      .string();
}

bool ProcessAlive(long pid) {
  if (pid <= 0) return false;
  if (kill(static_cast<pid_t>(pid), 0) == 0) return true;
  return errno == EPERM;
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw InputError(SourceMark{path, 0, 0}, "cannot write the file: a directory of that name "
                                             "exists");
  const std::string tmp = TemporaryName(path, "tmp");
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw InputError(SourceMark{path, 0, 0}, "cannot write the file");
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool flushed = std::fflush(f) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!written || !flushed || !closed) {
    fs::remove(tmp, ec);
    throw InputError(SourceMark{path, 0, 0}, "cannot write the file (disk full?)");
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ec2;
    fs::remove(tmp, ec2);
    throw InputError(SourceMark{path, 0, 0}, "cannot write the file: " + ec.message());
  }
}

int RemoveStaleTemporaries(const std::string& dir, const std::string& name,
                           const std::string& tag) {
  std::error_code ec;
  int removed = 0;
  const std::string infix = "." + tag + "-";
  for (fs::directory_iterator it(dir.empty() ? "." : dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string f = it->path().filename().string();
    if (f.size() < 2 || f[0] != '.') continue;
    const size_t at = f.rfind(infix);
    if (at == std::string::npos || at < 2) continue;
    if (!name.empty() && f.compare(1, at - 1, name) != 0) continue;
    if (!name.empty() && at - 1 != name.size()) continue;
    const std::string digits = f.substr(at + infix.size());
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      continue;
    if (ProcessAlive(std::stol(digits))) continue;
    std::error_code rm;
    if (fs::remove_all(it->path(), rm) > 0 && !rm) ++removed;
  }
  return removed;
}

std::string NormaliseOutDir(const std::string& out) {
  const auto strip = [](fs::path p) {  // "DIR/" -> "DIR"
    while (!p.empty() && !p.has_filename() && p.has_parent_path() && p != p.root_path())
      p = p.parent_path();
    return p;
  };
  fs::path p = strip(fs::path(out).lexically_normal());
  const std::string f = p.filename().string();
  if (p.empty() || f == "." || f == "..") p = strip(fs::absolute(p).lexically_normal());
  if (p.empty() || p == p.root_path())
    throw InputError(SourceMark{"<command line>", 0, 0},
                     fmt::format("--out {}: names the file-system root", out), "--out", out);
  return p.string();
}

bool ContainsCurrentDirectory(const std::string& dir) {
  std::error_code ec;
  const fs::path here = fs::absolute(fs::current_path(ec)).lexically_normal();
  const fs::path abs = fs::absolute(fs::path(dir)).lexically_normal();
  fs::path a;
  for (const auto& part : abs)
    if (!part.empty()) a /= part;
  fs::path h;
  for (const auto& part : here)
    if (!part.empty()) h /= part;
  auto ai = a.begin();
  auto hi = h.begin();
  for (; ai != a.end() && hi != h.end(); ++ai, ++hi)
    if (*ai != *hi) return false;
  return ai == a.end();
}

void CheckInputFile(const std::string& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st))
    throw std::invalid_argument(fmt::format("{}: cannot open file", path));
  if (!std::filesystem::is_regular_file(st))
    throw std::invalid_argument(
        fmt::format("{}: not a regular file (a directory, device or pipe)", path));
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_bytes)
    throw std::invalid_argument(fmt::format("{}: {} bytes, more than the {} MiB an input file may "
                                            "hold",
                                            path, size, max_bytes >> 20));
}

}  // namespace ambsynth
