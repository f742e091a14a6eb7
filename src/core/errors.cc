#include "ambsynth/core/errors.h"

#include <fmt/format.h>

namespace ambsynth {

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
  std::string out = mark.ToString();
  out += out.empty() ? "error: " : ": error: ";
  out += message;
  if (!key.empty() && !value.empty()) {
    out += fmt::format(" (key '{}', value '{}')", key, value);
  } else if (!key.empty()) {
    out += fmt::format(" (key '{}')", key);
  } else if (!value.empty()) {
    out += fmt::format(" (value '{}')", value);
  }
  return out;
}

namespace internal {
void CheckFailed(const char* expr, const char* file, int line, const std::string& msg) {
  throw InternalError(fmt::format("{}:{}: internal check failed: {}: {}", file, line, expr, msg));
}
}  // namespace internal

}  // namespace ambsynth
