#include "ambsynth/engine/progress.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace ambsynth {
namespace {

constexpr int kBarCells = 30;
constexpr double kRedrawInterval = 0.1;  // s: at most 10 redraws per second
constexpr double kPlainInterval = 30.0;  // s: longest gap between plain lines

std::function<double()> OrSteadyClock(std::function<double()> clock) {
  if (clock) return clock;
  return [] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
}

}  // namespace

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  const long long s = std::llround(std::max(0.0, seconds));
  if (s < 60) return fmt::format("{}s", s);
  if (s < 3600) return fmt::format("{}m{:02d}s", s / 60, s % 60);
  return fmt::format("{}h{:02d}m", s / 3600, (s % 3600) / 60);
}

Progress::Progress(std::string label, int total, std::FILE* out, bool tty,
                   std::function<double()> clock)
    : label_(std::move(label)),
      total_(total),
      out_(out ? out : stderr),
      tty_(tty),
      clock_(OrSteadyClock(std::move(clock))),
      start_(clock_()),
      last_write_(start_) {
  if (tty_) {
    std::lock_guard<std::mutex> lock(mu_);
    Draw(start_);
  }
}

Progress::~Progress() { Finish(); }

void Progress::Done(bool failed) {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  ++done_;
  if (failed) ++failed_;
  const double now = clock_();
  if (tty_) {
    if (done_ >= total_ || now - last_write_ >= kRedrawInterval) Draw(now);
    return;
  }
  if (done_ >= total_) return;  // the final line is Finish()'s
  const int decile = static_cast<int>(10LL * done_ / total_);
  if (decile > last_decile_ || now - last_write_ >= kPlainInterval) {
    std::fprintf(out_, "%s\n", LineAt(now).c_str());
    std::fflush(out_);
    last_write_ = now;
    last_decile_ = decile;
  }
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  finished_ = true;
  const double now = clock_();
  if (tty_) {
    Draw(now);
    std::fputc('\n', out_);
  } else {
    std::fprintf(out_, "%s\n", LineAt(now).c_str());
  }
  std::fflush(out_);
}

std::string Progress::Line() const {
  std::lock_guard<std::mutex> lock(mu_);
  return LineAt(clock_());
}

std::string Progress::LineAt(double now) const {
  std::string line = fmt::format("{}: {}/{}", label_, done_, total_);
  if (failed_ > 0) line += fmt::format(" ({} failed)", failed_);
  const double elapsed = now - start_;
  if (done_ > 0 && elapsed > 0) {
    const double rate = done_ / elapsed;  // evaluations per second, this run only
    line +=
        rate >= 1.0 ? fmt::format(" {:.1f}/s", rate) : fmt::format(" {:.1f} s/eval", 1.0 / rate);
    if (done_ < total_) line += ", ETA " + FormatDuration((total_ - done_) / rate);
  }
  if (done_ >= total_ && elapsed >= 0) line += ", elapsed " + FormatDuration(elapsed);
  return line;
}

void Progress::Draw(double now) {
  const double fraction = total_ > 0 ? std::min(1.0, static_cast<double>(done_) / total_) : 1.0;
  const int filled = static_cast<int>(fraction * kBarCells);
  std::string text = "[" + std::string(static_cast<std::size_t>(filled), '#') +
                     std::string(static_cast<std::size_t>(kBarCells - filled), '.') + "] " +
                     LineAt(now);
  const std::size_t width = text.size();
  if (width < last_width_) text.append(last_width_ - width, ' ');  // blank a longer old line
  std::fprintf(out_, "\r%s", text.c_str());
  std::fflush(out_);
  last_width_ = width;
  last_write_ = now;
}

}  // namespace ambsynth
