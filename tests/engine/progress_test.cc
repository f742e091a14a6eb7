// Progress reporter: rate and ETA arithmetic with an injected clock, duration
// formats, plain (non-terminal) line cadence, in-place terminal redraws, and
// concurrent Done() calls.
#include "ambsynth/engine/progress.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace ambsynth {
namespace {

// A manual clock: tests set `now` (seconds) between calls.
struct FakeClock {
  double now = 1000.0;  // arbitrary origin: only differences matter
  std::function<double()> Fn() {
    return [this] { return now; };
  }
};

// An anonymous temporary file; Text() reads everything written so far.
class Capture {
 public:
  Capture() : f_(std::tmpfile()) {}
  ~Capture() { std::fclose(f_); }
  std::FILE* get() const { return f_; }
  std::string Text() const {
    std::fflush(f_);
    const long end = std::ftell(f_);
    std::rewind(f_);
    std::string s(static_cast<std::size_t>(end), '\0');
    const std::size_t got = std::fread(s.data(), 1, s.size(), f_);
    s.resize(got);
    std::fseek(f_, 0, SEEK_END);
    return s;
  }

 private:
  std::FILE* f_;
};

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {
      lines.push_back(text.substr(pos));
      break;
    }
    lines.push_back(text.substr(pos, nl - pos));
    pos = nl + 1;
  }
  return lines;
}

TEST(Progress, DurationFormats) {
  EXPECT_EQ(FormatDuration(0), "0s");
  EXPECT_EQ(FormatDuration(45), "45s");
  EXPECT_EQ(FormatDuration(59.4), "59s");
  EXPECT_EQ(FormatDuration(59.6), "1m00s");  // rounded to the second first
  EXPECT_EQ(FormatDuration(187), "3m07s");
  EXPECT_EQ(FormatDuration(3599), "59m59s");
  EXPECT_EQ(FormatDuration(3600), "1h00m");
  EXPECT_EQ(FormatDuration(3725), "1h02m");  // 1 h 2 min 5 s: whole minutes
  EXPECT_EQ(FormatDuration(-3), "0s");
}

TEST(Progress, RateAndEtaFromThisRunsEvaluations) {
  Capture out;
  FakeClock clock;
  Progress p("sweep 'x'", 100, out.get(), false, clock.Fn());
  EXPECT_EQ(p.Line(), "sweep 'x': 0/100");  // no rate before the first evaluation
  for (int i = 0; i < 10; ++i) p.Done(i == 3 || i == 7);
  clock.now += 20;
  // 10 in 20 s: 0.5/s, shown as 2.0 s/eval; 90 left / 0.5 per s = 180 s.
  EXPECT_EQ(p.Line(), "sweep 'x': 10/100 (2 failed) 2.0 s/eval, ETA 3m00s");
  // 37 of 200 after 19.47 s: 1.9/s; 163 / (37 / 19.47) = 85.77 s -> 1m26s.
  FakeClock c2;
  Progress q("sweep 'y'", 200, out.get(), false, c2.Fn());
  for (int i = 0; i < 37; ++i) q.Done(false);
  c2.now += 19.47;
  EXPECT_EQ(q.Line(), "sweep 'y': 37/200 1.9/s, ETA 1m26s");
  // Exactly one per second is a rate, not seconds per evaluation.
  c2.now = 1000.0 + 37;
  EXPECT_EQ(q.Line(), "sweep 'y': 37/200 1.0/s, ETA 2m43s");
  // Slow: 12.3 s per evaluation, 196 left -> 2410.8 s -> 40m11s.
  FakeClock c3;
  Progress r("opt", 200, out.get(), false, c3.Fn());
  for (int i = 0; i < 4; ++i) r.Done(false);
  c3.now += 4 * 12.3;
  EXPECT_EQ(r.Line(), "opt: 4/200 12.3 s/eval, ETA 40m11s");
  // Hours: 1 of 1000 in 4 s -> 999 * 4 = 3996 s -> 1h06m.
  FakeClock c4;
  Progress h("long", 1000, out.get(), false, c4.Fn());
  h.Done(false);
  c4.now += 4;
  EXPECT_EQ(h.Line(), "long: 1/1000 4.0 s/eval, ETA 1h06m");
}

TEST(Progress, FinalLineShowsElapsedTime) {
  Capture out;
  FakeClock clock;
  Progress p("sweep 'x'", 4, out.get(), false, clock.Fn());
  for (int i = 0; i < 4; ++i) {
    clock.now += 0.25;
    p.Done(i == 0);
  }
  p.Finish();
  p.Finish();     // idempotent
  p.Done(false);  // after Finish: ignored
  EXPECT_EQ(p.Line(), "sweep 'x': 4/4 (1 failed) 4.0/s, elapsed 1s");
  const auto lines = Lines(out.Text());
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(), "sweep 'x': 4/4 (1 failed) 4.0/s, elapsed 1s");
}

TEST(Progress, PlainOutputWritesOneLinePerTenPercentPlusTheFinalLine) {
  Capture out;
  FakeClock clock;
  {
    Progress p("sweep 'x'", 100, out.get(), false, clock.Fn());
    for (int i = 0; i < 100; ++i) {
      clock.now += 0.5;  // 50 s in all: never 30 s without a line
      p.Done(false);
    }
    p.Finish();
  }  // the destructor does not write a second final line
  const std::string text = out.Text();
  EXPECT_EQ(text.find('\r'), std::string::npos);
  const auto lines = Lines(text);
  // 10 %, 20 %, ... 90 % and the final 100/100 line.
  ASSERT_EQ(lines.size(), 10u) << text;
  EXPECT_EQ(lines[0], "sweep 'x': 10/100 2.0/s, ETA 45s");
  EXPECT_EQ(lines[8].rfind("sweep 'x': 90/100", 0), 0u) << lines[8];
  EXPECT_EQ(lines[9], "sweep 'x': 100/100 2.0/s, elapsed 50s");
}

TEST(Progress, PlainOutputWritesEveryThirtySecondsWhenSlow) {
  Capture out;
  FakeClock clock;
  Progress p("slow", 1000, out.get(), false, clock.Fn());
  // 50 evaluations 2 s apart (100 s): no decile is reached (10 % = 100), so a
  // line comes at 30 s, 60 s and 90 s of the clock since the previous line.
  for (int i = 0; i < 50; ++i) {
    clock.now += 2;
    p.Done(false);
  }
  const auto lines = Lines(out.Text());
  ASSERT_EQ(lines.size(), 3u) << out.Text();
  EXPECT_EQ(lines[0].rfind("slow: 15/1000 2.0 s/eval", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("slow: 30/1000", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("slow: 45/1000", 0), 0u) << lines[2];
}

TEST(Progress, TerminalRedrawsOneLineInPlaceWithABar) {
  Capture out;
  FakeClock clock;
  Progress p("sweep 'x'", 10, out.get(), true, clock.Fn());
  for (int i = 0; i < 10; ++i) {
    clock.now += 0.2;  // slower than the redraw limit: every evaluation redraws
    p.Done(false);
  }
  p.Finish();
  const std::string text = out.Text();
  // One line: redraws only with '\r', a single newline at the end.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
  EXPECT_EQ(text.back(), '\n');
  // Construction (0/10) + 10 evaluations + Finish.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\r'), 12);
  EXPECT_NE(text.find("\r[" + std::string(30, '.') + "] sweep 'x': 0/10"), std::string::npos);
  EXPECT_NE(text.find("\r[" + std::string(15, '#') + std::string(15, '.') +
                      "] sweep 'x': 5/10 5.0/s, ETA 1s"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\r[" + std::string(30, '#') + "] sweep 'x': 10/10 5.0/s, elapsed 2s"),
            std::string::npos)
      << text;
}

TEST(Progress, TerminalRedrawsAtMostTenTimesPerSecond) {
  Capture out;
  FakeClock clock;
  Progress p("fast", 1000, out.get(), true, clock.Fn());
  for (int i = 0; i < 1000; ++i) {
    clock.now += 0.001;  // 1000 evaluations in 1 s
    p.Done(false);
  }
  const std::string text = out.Text();
  const auto redraws = std::count(text.begin(), text.end(), '\r');
  // Construction, every 0.1 s (10 in 1 s) and the last evaluation at most.
  EXPECT_LE(redraws, 12);
  EXPECT_GE(redraws, 10);
  EXPECT_NE(text.find("] fast: 1000/1000"), std::string::npos);
}

TEST(Progress, ShorterRedrawBlanksTheRestOfALongerLine) {
  Capture out;
  FakeClock clock;
  Progress p("x", 3, out.get(), true, clock.Fn());
  clock.now += 100;
  p.Done(false);  // "x: 1/3 100.0 s/eval, ETA 3m20s"
  clock.now += 0.5;
  p.Done(false);  // "x: 2/3 50.2 s/eval, ETA 50s": 3 characters shorter
  const std::string text = out.Text();
  const std::size_t last = text.rfind('\r');
  const std::size_t before = text.rfind('\r', last - 1);
  EXPECT_GE(text.size() - last, last - before) << text;  // padded to the old width
}

TEST(Progress, ConcurrentDoneCallsAreAllCounted) {
  for (const bool tty : {false, true}) {
    Capture out;
    Progress p("sweep 'mt'", 1000, out.get(), tty);  // real steady clock
    std::vector<std::thread> workers;
    for (int t = 0; t < 4; ++t)
      workers.emplace_back([&p, t] {
        for (int i = 0; i < 250; ++i) p.Done(t == 0 && i < 10);
      });
    for (auto& w : workers) w.join();
    p.Finish();
    EXPECT_EQ(p.Line().rfind("sweep 'mt': 1000/1000 (10 failed)", 0), 0u) << p.Line();
    const std::string text = out.Text();
    const std::size_t start = tty ? text.rfind('\r') + 1 : 0;
    const auto lines = Lines(text.substr(start));
    ASSERT_FALSE(lines.empty());
    const std::string final_line =
        tty ? lines.back().substr(lines.back().find("] ") + 2) : lines.back();
    EXPECT_EQ(final_line.rfind("sweep 'mt': 1000/1000 (10 failed)", 0), 0u) << final_line;
    if (!tty) {
      // Whole lines only, never two workers' text on one line.
      for (const auto& l : lines) EXPECT_EQ(l.rfind("sweep 'mt': ", 0), 0u) << l;
    }
  }
}

}  // namespace
}  // namespace ambsynth
