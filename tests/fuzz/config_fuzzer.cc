// libFuzzer target of the study loader: bytes -> LoadConfigString ->
// ApplyOverride -> ParseStudy.
//
// Contract under test (study/config_tree.h, core/errors.h): whatever the
// bytes, loading and parsing a study either succeeds or throws InputError,
// within the load limits; the InputError's text is printable (valid UTF-8,
// no control characters) and bounded in size. Anything else is a bug that
// this target turns into an abort, so libFuzzer records the input: another
// exception (std::out_of_range, InternalError from an AMB_CHECK, ...), a
// sanitizer report, a hang (-timeout) or a blow-up (-rss_limit_mb).
//
// Input format: a study file. Leading lines of the form
//   #set PATH=VALUE
// (YAML comments, so the rest parses the same and line numbers stay true)
// are also applied as --set overrides between the load and ParseStudy.
//
// Sandbox. The text is loaded as if it were studies/fuzz.yaml of the source
// tree, so `include: ../configs/rotors/X.yaml` and the other relative paths
// of the bundled studies resolve. The loader and ParseStudy read files named
// by the input (include, model import matrices, fit data) but never write
// one. So that the fuzzer reads nothing outside the bundled studies/ and
// configs/ trees (not /etc, /proc, nor build outputs that change while it
// runs), every input is screened first: each scalar that could name another
// directory (one with a '/' or "..") must resolve inside those trees from
// every directory a relative path could be resolved against (the trees'
// directories; the working directory for --set values). An input that fails
// the screen is skipped (returns -1: not added to the corpus).
//
// Environment: AMBSYNTH_FUZZ_ROOT overrides the source tree compiled in;
// AMBSYNTH_FUZZ_VERBOSE=1 prints each input's outcome (the InputError, or
// "accepted"; "skipped" when the screen refuses it), e.g. when running single
// files to write a regression case.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <typeinfo>
#include <vector>

#include "ambsynth/core/errors.h"
#include "ambsynth/study/config_tree.h"
#include "ambsynth/study/study_config.h"

#ifndef AMBSYNTH_SOURCE_DIR
#error "AMBSYNTH_SOURCE_DIR must name the source tree (tests/fuzz/CMakeLists.txt)"
#endif

namespace {

namespace fs = std::filesystem;

// At most this many leading `#set` lines are applied.
constexpr int kMaxOverrides = 32;

struct Sandbox {
  fs::path studies_dir;         // canonical <root>/studies
  std::string study_file;       // <root>/studies/fuzz.yaml (need not exist)
  std::vector<fs::path> roots;  // canonical trees that may be read
  std::vector<fs::path> bases;  // every directory in `roots`
  fs::path cwd;                 // canonical working directory
  bool overrides_enabled = false;
  bool verbose = false;
};

Sandbox* g_sandbox = nullptr;

[[noreturn]] void Die(const std::string& what) {
  std::fprintf(stderr, "config_fuzzer: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

bool Inside(const fs::path& p, const std::vector<fs::path>& roots) {
  const std::string s = p.string();
  for (const auto& r : roots) {
    const std::string rs = r.string();
    if (s == rs ||
        (s.size() > rs.size() && s.compare(0, rs.size(), rs) == 0 && s[rs.size()] == '/'))
      return true;
  }
  return false;
}

// Whether `s`, read as a path relative to any of `bases`, stays inside the
// sandbox. A single name (no '/', not "..") resolves inside its base: the
// trees hold no symbolic links (checked at start-up), and the working
// directory is a base only when it lies inside a tree.
bool PathStaysInside(const std::string& s, const std::vector<fs::path>& bases) {
  if (s.find('/') == std::string::npos && s != "..") return true;
  const fs::path p(s);
  for (const auto& base : bases) {
    std::error_code ec;
    const fs::path resolved = fs::weakly_canonical(p.is_absolute() ? p : base / p, ec);
    if (ec || !Inside(resolved, g_sandbox->roots)) return false;
  }
  return true;
}

// Every scalar (keys included) of the YAML text that the loader will see
// passes PathStaysInside. The loader parses the same text with the same
// yaml-cpp call before it opens any file, so when this parse fails, the load
// fails before any file access too. Aliased nodes are shared (even
// recursively), so the walk visits each distinct node once: nodes are
// bucketed by position and kind, then told apart with Node::is().
bool ScalarsStayInside(const std::string& text) {
  // The loader rejects these before yaml-cpp sees them.
  if (text.size() > ambsynth::kMaxConfigFileBytes ||
      ambsynth::FindBadTextByte(text) != std::string_view::npos)
    return true;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return true;
  }
  std::map<std::tuple<int, int, int, int>, std::vector<YAML::Node>> seen;
  std::vector<YAML::Node> todo = {root};
  while (!todo.empty()) {
    const YAML::Node node = todo.back();
    todo.pop_back();
    if (node.IsScalar()) {
      if (!PathStaysInside(node.Scalar(), g_sandbox->bases)) return false;
      continue;
    }
    if (!node.IsMap() && !node.IsSequence()) continue;
    const YAML::Mark m = node.Mark();
    auto& bucket = seen[{m.pos, m.line, m.column, static_cast<int>(node.Type())}];
    bool visited = false;
    for (const auto& other : bucket) visited = visited || other.is(node);
    if (visited) continue;
    bucket.push_back(node);
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (node.IsMap()) {
        todo.push_back(it->first);
        todo.push_back(it->second);
      } else {
        todo.push_back(*it);
      }
    }
  }
  return true;
}

// The leading "#set PATH=VALUE" lines.
std::vector<std::string> LeadingOverrides(const std::string& text) {
  static constexpr std::string_view kPrefix = "#set ";
  std::vector<std::string> out;
  size_t pos = 0;
  while (static_cast<int>(out.size()) < kMaxOverrides &&
         text.compare(pos, kPrefix.size(), kPrefix) == 0) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    out.push_back(text.substr(pos + kPrefix.size(), end - pos - kPrefix.size()));
    pos = end + 1;
    if (pos >= text.size()) break;
  }
  return out;
}

// The rendered text of an InputError is safe to print and bounded
// (core/errors.h): checked here on every rejected input.
void CheckRendered(const ambsynth::InputError& e) {
  const std::string_view what = e.what();
  if (ambsynth::FindBadTextByte(what) != std::string_view::npos)
    Die("InputError::what() is not UTF-8 text: " + std::string(what));
  for (size_t i = 0; i < what.size(); ++i) {
    const auto c = static_cast<unsigned char>(what[i]);
    // C0 and DEL; C1 (U+0080-U+009F) is 0xC2 0x80-0x9F in UTF-8.
    const bool c1 =
        c == 0xC2 && i + 1 < what.size() && static_cast<unsigned char>(what[i + 1]) < 0xA0;
    if (c < 0x20 || c == 0x7F || c1)
      Die("InputError::what() holds a control character: " + std::string(what));
  }
  // Mark (escaped: at most 4 bytes per byte), message (1000 bytes escaped,
  // or 2 x 400 + the omission note), key and value (200 bytes escaped, plus
  // the truncation note), and the fixed text around them.
  const size_t limit = 4 * e.mark().ToString().size() + 4 * 1000 + 2 * (4 * 200 + 64) + 128;
  if (what.size() > limit)
    Die("InputError::what() of " + std::to_string(what.size()) + " bytes (limit " +
        std::to_string(limit) + "): " + std::string(what.substr(0, 2000)));
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  auto* sb = new Sandbox;
  const char* env_root = std::getenv("AMBSYNTH_FUZZ_ROOT");
  std::error_code ec;
  const fs::path root = fs::canonical(env_root && *env_root ? env_root : AMBSYNTH_SOURCE_DIR, ec);
  if (ec) Die("cannot resolve the source tree: " + ec.message());
  for (const char* tree : {"studies", "configs"}) {
    const fs::path dir = fs::canonical(root / tree, ec);
    if (ec || !fs::is_directory(dir)) Die("no directory " + (root / tree).string());
    sb->roots.push_back(dir);
    sb->bases.push_back(dir);
    for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
         ++it) {
      if (it->is_symlink())
        Die("symbolic link " + it->path().string() +
            " in a sandbox tree: PathStaysInside assumes none");
      if (it->is_directory()) sb->bases.push_back(it->path());
    }
  }
  sb->studies_dir = sb->roots[0];
  sb->study_file = (sb->studies_dir / "fuzz.yaml").string();
  sb->cwd = fs::canonical(fs::current_path(), ec);
  // A --set value names a file relative to the working directory when the
  // override creates the mapping that holds it.
  sb->overrides_enabled = !ec && Inside(sb->cwd, sb->roots);
  if (!sb->overrides_enabled)
    std::fprintf(stderr,
                 "config_fuzzer: the working directory is outside %s: '#set' lines are not "
                 "applied (scripts/fuzz.sh runs from studies/)\n",
                 sb->studies_dir.c_str());
  const char* verbose = std::getenv("AMBSYNTH_FUZZ_VERBOSE");
  sb->verbose = verbose && std::strcmp(verbose, "1") == 0;
  g_sandbox = sb;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> overrides =
      g_sandbox->overrides_enabled ? LeadingOverrides(text) : std::vector<std::string>();
  const auto skip = [] {
    if (g_sandbox->verbose)
      std::fprintf(stderr, "config_fuzzer: skipped (a path leaves the sandbox)\n");
    return -1;
  };
  if (!ScalarsStayInside(text)) return skip();
  if (!overrides.empty()) {
    std::vector<fs::path> bases = g_sandbox->bases;
    bases.push_back(g_sandbox->cwd);
    for (const auto& o : overrides) {
      const size_t eq = o.find('=');
      if (eq != std::string::npos && !PathStaysInside(o.substr(eq + 1), bases)) return skip();
    }
  }
  try {
    ambsynth::ConfigNode root =
        ambsynth::LoadConfigString(text, g_sandbox->study_file, g_sandbox->studies_dir.string());
    for (const auto& o : overrides) ambsynth::ApplyOverride(&root, o);
    const ambsynth::Study study = ambsynth::ParseStudy(root, g_sandbox->study_file);
    (void)study;
    if (g_sandbox->verbose) std::fprintf(stderr, "config_fuzzer: accepted\n");
  } catch (const ambsynth::InputError& e) {
    // The expected outcome for bad input.
    CheckRendered(e);
    if (g_sandbox->verbose) std::fprintf(stderr, "config_fuzzer: InputError: %s\n", e.what());
  } catch (const std::exception& e) {
    Die(std::string("uncaught ") + typeid(e).name() + ": " + e.what());
  } catch (...) {
    Die("uncaught exception of unknown type");
  }
  return 0;
}
