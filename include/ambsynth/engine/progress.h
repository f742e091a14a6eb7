// Progress reporting for long sweeps: a status such as
//   sweep 'flywheel_rootlocus': 37/200 (2 failed) 1.9/s, ETA 1m26s
// written to stderr while worker threads finish evaluations.
//
// Decisions:
//   - Rate and ETA count only the evaluations of this run: `total` is what this
//     run has to do (a resumed run's skipped evaluations are not in it), and the
//     clock starts at construction. The rate is shown as "1.9/s", or as
//     "12.3 s/eval" when slower than one evaluation per second; no rate or ETA
//     before the first evaluation. ETA = remaining / rate, rounded to the second
//     and written "45s", "3m07s" or "1h02m" (hours and whole minutes). Once all
//     are done the ETA becomes the run time: "..., elapsed 1m45s".
//   - On a terminal the line is redrawn in place: "\r[#####.....] <status>"
//     with a 30-cell bar, padded with blanks over a longer previous line. It is
//     drawn at construction (0/total: the run has started) and then at most 10
//     times per second of the clock (the draw that completes the total is never
//     skipped); Finish() ends it with a newline.
//   - Not a terminal (a log file, CI): one plain line per 10 % decile crossed
//     (10 %, 20 %, ... 90 %) or after 30 s of the clock without a line,
//     whichever comes first; the 100 % line is the one Finish() writes, so a
//     run of 100 fast evaluations writes 9 + 1 lines.
//   - Thread-safe: every member locks one mutex, and a line is written and
//     flushed whole under it, so lines of several workers never interleave.
//   - Finish() is idempotent and the destructor calls it, so an exception in the
//     caller does not leave a terminal line without its newline.
#pragma once

#include <cstddef>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>

namespace ambsynth {

class Progress {
 public:
  /// total: evaluations to do in this run; label e.g. "sweep 'flywheel_rootlocus'";
  /// out: where to write (nullptr: stderr); tty: whether `out` is a terminal (the
  /// caller passes isatty(fileno(stderr))). clock: seconds, injectable for tests
  /// (empty: std::chrono::steady_clock); it is called under the lock.
  Progress(std::string label, int total, std::FILE* out = stderr, bool tty = false,
           std::function<double()> clock = {});
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// One evaluation finished (failed: it ended with status failed).
  void Done(bool failed);
  /// Writes the final line (with a newline on a terminal). Later calls do nothing.
  void Finish();
  /// The text of the current status, e.g. "sweep 'x': 37/200 (2 failed) 1.9/s, ETA 1m26s".
  std::string Line() const;

 private:
  std::string LineAt(double now) const;  // mu_ held
  void Draw(double now);                 // tty redraw; mu_ held

  const std::string label_;
  const int total_;
  std::FILE* const out_;
  const bool tty_;
  const std::function<double()> clock_;
  const double start_;

  mutable std::mutex mu_;
  int done_ = 0;
  int failed_ = 0;
  bool finished_ = false;
  double last_write_;           // clock at the last line or redraw
  int last_decile_ = 0;         // non-tty: decile of the last line
  std::size_t last_width_ = 0;  // tty: characters of the last redraw
};

/// "45s", "3m07s", "1h02m" for a duration in seconds (rounded to the second).
std::string FormatDuration(double seconds);

}  // namespace ambsynth
