#include "ambsynth/core/errors.h"

#include <fmt/format.h>

#include <string_view>

namespace ambsynth {

namespace {

constexpr size_t kMaxEchoBytes = 200;
constexpr size_t kMaxMessageBytes = 1000;
constexpr size_t kMessageKeepBytes = 400;

// Length of the well-formed UTF-8 sequence starting at s[i] (RFC 3629: no
// overlong forms, no surrogates, at most U+10FFFF), or 0.
size_t Utf8Length(std::string_view s, size_t i) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (size_t k = 2; k < n; ++k)
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  return n;
}

std::string Escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const size_t n = Utf8Length(s, i);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (n == 0 || c < 0x20 || c == 0x7F) {
      out += fmt::format("\\x{:02X}", c);
    } else if (n == 2 && c == 0xC2 && static_cast<unsigned char>(s[i + 1]) < 0xA0) {
      // A C1 control (U+0080-U+009F, e.g. U+009B, which some terminals read
      // as CSI): escaped byte by byte like the C0 controls.
      out += fmt::format("\\x{:02X}\\x{:02X}", c, static_cast<unsigned char>(s[i + 1]));
      i += 2;
      continue;
    } else {
      out.append(s.substr(i, n));
      i += n;
      continue;
    }
    ++i;
  }
  return out;
}

// Moves `n` back to the start of a UTF-8 character.
size_t CharStart(std::string_view s, size_t n) {
  while (n > 0 && n < s.size() && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return n;
}

std::string EchoValue(std::string_view s) {
  if (s.size() <= kMaxEchoBytes) return Escape(s);
  return fmt::format("{}... (truncated, {} bytes)",
                     Escape(s.substr(0, CharStart(s, kMaxEchoBytes))), s.size());
}

std::string EchoMessage(std::string_view s) {
  if (s.size() <= kMaxMessageBytes) return Escape(s);
  const size_t head = CharStart(s, kMessageKeepBytes);
  const size_t tail = CharStart(s, s.size() - kMessageKeepBytes);
  return fmt::format("{} ... ({} bytes omitted) ... {}", Escape(s.substr(0, head)), tail - head,
                     Escape(s.substr(tail)));
}

}  // namespace

size_t FindBadTextByte(std::string_view text) {
  for (size_t i = 0; i < text.size();) {
    const size_t n = text[i] == '\0' ? 0 : Utf8Length(text, i);
    if (n == 0) return i;
    i += n;
  }
  return std::string_view::npos;
}

std::string SourceMark::ToString() const {
  if (line <= 0) return file;
  if (col <= 0) return fmt::format("{}:{}", file, line);
  return fmt::format("{}:{}:{}", file, line, col);
}

InputError::InputError(SourceMark mark, std::string message, std::string key, std::string value)
    : std::runtime_error(Render(mark, message, key, value)),
      mark_(std::move(mark)),
      message_(std::move(message)),
      key_(std::move(key)),
      value_(std::move(value)) {}

std::string InputError::Render(const SourceMark& mark, const std::string& message,
                               const std::string& key, const std::string& value) {
  std::string out = Escape(mark.ToString());
  out += out.empty() ? "error: " : ": error: ";
  out += EchoMessage(message);
  if (!key.empty() && !value.empty()) {
    out += fmt::format(" (key '{}', value '{}')", EchoValue(key), EchoValue(value));
  } else if (!key.empty()) {
    out += fmt::format(" (key '{}')", EchoValue(key));
  } else if (!value.empty()) {
    out += fmt::format(" (value '{}')", EchoValue(value));
  }
  return out;
}

namespace internal {
void CheckFailed(const char* expr, const char* file, int line, const std::string& msg) {
  throw InternalError(fmt::format("{}:{}: internal check failed: {}: {}", file, line, expr, msg));
}
}  // namespace internal

}  // namespace ambsynth
