// Error types of ambsynth.
//
// Bad user input is reported with InputError: it carries the source location
// (file, line, column, 1-based), the offending key and value, and renders as
//   file:line:col: error: <message> (key 'k', value 'v')
// The rendered text (what()) is safe to print whatever the input was: control
// characters and bytes that are not UTF-8 are escaped (\n, \t, \xNN), the
// key and the value are each cut to their first 200 bytes followed by
// "... (truncated, N bytes)", and a message longer than 1000 bytes keeps its
// first and last 400 bytes. message(), key() and value() stay unchanged.
// The CLI maps InputError to exit code 2. A broken internal assumption is an
// AMB_CHECK failure (InternalError, exit code 3). Numerical non-convergence
// of an analysis (an unrefined eigenpair, a convergence check that moved) is a
// status in its Result, reported with the result. A solver failure that leaves
// no result at all (a singular frequency-response matrix, a closed-loop basis
// that could not be built) is a std::runtime_error: a sweep records it as a
// failed evaluation with its message and goes on; a single run exits with 3.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace ambsynth {

/// Where a value came from: a file position, or "<command line>" for --set.
struct SourceMark {
  std::string file;  ///< path as given by the user (or "<command line>")
  int line = 0;      ///< 1-based; 0 when unknown
  int col = 0;       ///< 1-based; 0 when unknown

  /// "file:line:col", or just "file" when the position is unknown.
  std::string ToString() const;
};

/// Bad input: a config value, a file, a command-line argument.
class InputError : public std::runtime_error {
 public:
  InputError(SourceMark mark, std::string message, std::string key = {}, std::string value = {});

  const SourceMark& mark() const { return mark_; }
  const std::string& message() const { return message_; }
  const std::string& key() const { return key_; }
  const std::string& value() const { return value_; }

 private:
  static std::string Render(const SourceMark& mark, const std::string& message,
                            const std::string& key, const std::string& value);
  SourceMark mark_;
  std::string message_;
  std::string key_;
  std::string value_;
};

/// The offset of the first byte of `text` that is a NUL or not part of
/// well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing above
/// U+10FFFF), or std::string_view::npos for clean text. The config loader
/// rejects such input before it reaches yaml-cpp or a JSON writer.
size_t FindBadTextByte(std::string_view text);

/// A broken internal invariant (a bug in ambsynth, not in the input).
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace internal {
[[noreturn]] void CheckFailed(const char* expr, const char* file, int line, const std::string& msg);
}  // namespace internal

}  // namespace ambsynth

/// Always-on internal check: throws InternalError with the expression and location.
#define AMB_CHECK(cond, msg)                                                          \
  do {                                                                                \
    if (!(cond)) ::ambsynth::internal::CheckFailed(#cond, __FILE__, __LINE__, (msg)); \
  } while (false)
