// Hostile input (README "Hostile input, fuzzing and sanitizers"): inputs that
// once crashed the loader, exhausted memory, were silently half-read or failed
// only deep inside an analysis. Each is rejected by `ambsynth validate` and
// `ambsynth run` with exit code 2 and one bounded message
//   FILE:LINE:COL: error: <what> ...
// naming the line at fault; `run` writes nothing. The CLI runs under a hang
// guard (timeout) and, outside AddressSanitizer builds (which reserve terabytes
// of address space), an address-space limit of 2 GiB, so that an alias bomb or
// a huge design that allocated before it checked would fail the test rather
// than the machine. No time is asserted.
//
// Most cases mutate the valid base study tests/study/data/bad_input_base.yaml
// (its line numbers; the mutation asserts the replaced text is on that line).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ambsynth/rotor/matrix_import.h"
#include "ambsynth/study/config_tree.h"
#include "ambsynth/study/sweep_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

namespace fs = std::filesystem;
using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

struct Hostile {
  std::string name;
  std::string text;     ///< the whole study file (bytes)
  int line = 0;         ///< expected error line (1-based)
  std::string message;  ///< substring of the message
};

// The base study with `old_text` on line `line` replaced by `new_text`.
std::string Mutate(int line, const std::string& old_text, const std::string& new_text) {
  return ::ambsynth::testing::MutateLine("tests/study/data/bad_input_base.yaml", line, old_text,
                                         new_text);
}

std::string Base() { return ReadText(SourcePath("tests/study/data/bad_input_base.yaml")); }

// "a: &a [x, x, ...]" then each level nine aliases of the previous: 9^levels
// nodes from a few hundred bytes.
std::string AliasBomb(int levels) {
  std::string t = "study: {name: bomb}\nl0: &l0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= levels; ++i) {
    t += fmt::format("l{}: &l{} [", i, i);
    for (int k = 0; k < 9; ++k) t += fmt::format("{}*l{}", k ? ", " : "", i - 1);
    t += "]\n";
  }
  return t;
}

std::vector<Hostile> Cases() {
  std::vector<Hostile> c;
  c.push_back({"RecursiveAlias",
               "study: {name: loop}\ncontrollers: &c\n  - bearings: [a]\n    leads: *c\n", 0,
               "nesting deeper than 64 levels: a recursive alias?"});
  c.push_back({"AliasBomb", AliasBomb(9), 0, "after expanding aliases: an alias bomb?"});
  c.push_back({"SecondDocument", Base() + "---\nstudy: {name: other}\n", 82,
               "a second YAML document"});
  c.push_back({"UnitExponentOutOfRange", Mutate(20, "300 mm", "600 mm^99999999999"), 20,
               "unit exponent '99999999999' in 'mm^99999999999' is out of range"});
  c.push_back({"IntegerOutOfRange", Mutate(24, "elements: 6", "elements: 99999999999"), 24,
               "integer out of range"});
  c.push_back({"HugeLength", Mutate(20, "300 mm", "1e308 km"), 20,
               "1e308 km = 1e311 m is outside the plausible range of a length"});
  c.push_back({"DenormalLength", Mutate(21, "20 mm", "1e-320 m"), 21,
               "outside the plausible range of a length"});
  c.push_back({"HugeNegativeStiffness", Mutate(54, "1e6 N/m", "-1e308 N/m"), 54,
               "outside the plausible range"});
  c.push_back({"NulByte",
               Mutate(3, "valid base study", std::string("valid base\0study", 15)), 3,
               "NUL byte in the text"});
  c.push_back({"Latin1Byte", Mutate(3, "valid base study", "valid base \xE9tude"), 3,
               "invalid UTF-8 (byte 0xE9)"});
  c.push_back({"UnclosedQuoteOnLine1",
               "study: {name: \"unclosed}\n" + Base().substr(Base().find('\n') + 1), 1,
               "unclosed quote opened here"});
  c.push_back({"HugeLatinHypercube",
               Base() +
                   "sweep:\n  method: lhs\n  samples: 2000000000\n  variables:\n"
                   "    - {name: ka, path: model.springs.brgA.k, from: 1e5, to: 1e7}\n",
               84, "asks for 2000000000 evaluations; a sweep takes at most 1000000"});
  c.push_back({"HugeOptimisationBudget",
               Base() +
                   "optimize:\n  max_evaluations: 2000000000\n  multistart: 1000\n  variables:\n"
                   "    - {name: ka, path: model.springs.brgA.k, from: 1e5, to: 1e7}\n"
                   "  objective: {metric: modal.first_frequency_hz}\n",
               83, "2e+12 evaluations (1 stage(s) x 1000 start(s) x 2000000000)"});
  // A device as fit data would be read without end (a FIFO would block).
  c.push_back({"FitDataIsADevice",
               Base() + "fit:\n  data: /dev/zero\n  variables:\n"
                        "    - {name: ka, path: model.springs.brgA.k, from: 1e5, to: 1e7, start: "
                        "1e6}\n",
               83, "not a regular file"});
  std::string grid = Base() + "sweep:\n  method: grid\n  variables:\n";
  int var = 0;
  for (const char* s : {"brgA.k", "brgB.k", "mount.k", "brgA.c"})
    grid += fmt::format("    - {{name: v{}, path: model.springs.{}, from: 1e2, to: 1e7, points: "
                        "100000}}\n",
                        var++, s);
  c.push_back({"HugeGrid", grid, 85,
               "a grid of 100000 x 100000 x 100000 x 100000 = 1e+20 evaluations"});
  return c;
}

void PrintTo(const Hostile& h, std::ostream* os) { *os << h.name; }

struct Outcome {
  int exit_code = -1;
  std::string err;
};

// The CLI under the hang guard and (outside ASan) the address-space limit.
Outcome RunGuarded(const TempDir& dir, const std::string& args) {
  const std::string limit = kAddressSanitizer ? "" : "ulimit -v 2097152; ";
  const std::string cmd = "(" + limit + "exec timeout 60 " + AMBSYNTH_CLI + " " + args +
                          ") >/dev/null 2>" + dir.File("err.txt");
  const int status = std::system(cmd.c_str());
  Outcome o;
  if (WIFEXITED(status)) o.exit_code = WEXITSTATUS(status);
  o.err = ReadText(dir.File("err.txt"));
  return o;
}

class HostileInput : public ::testing::TestWithParam<Hostile> {};

TEST_P(HostileInput, ExitsWithCode2AtTheLineWithABoundedMessage) {
  const Hostile& h = GetParam();
  TempDir dir;
  const std::string study = dir.Write("study.yaml", h.text);
  for (const std::string command : {"validate", "run"}) {
    const std::string extra = command == "run" ? " --out " + dir.File("run") : "";
    const Outcome o = RunGuarded(dir, command + " " + study + extra);
    EXPECT_EQ(o.exit_code, 2) << command << ": " << o.err;  // 124: hung; 134/137: crashed
    const std::string prefix = study + ":" + (h.line ? std::to_string(h.line) + ":" : "");
    EXPECT_EQ(o.err.rfind(prefix, 0), 0u) << "expected '" << prefix << "...' in: " << o.err;
    EXPECT_NE(o.err.find(": error: "), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(h.message), std::string::npos) << "'" << h.message << "' in: " << o.err;
    // One line of at most ~1.5 KB: no NUL, no raw byte of the input, no echo of a whole file.
    EXPECT_LT(o.err.size(), 1500u) << o.err.substr(0, 300);
    EXPECT_EQ(o.err.find('\0'), std::string::npos);
    EXPECT_EQ(o.err.find('\xE9'), std::string::npos);
    EXPECT_FALSE(fs::exists(dir.File("run"))) << command;
  }
}

INSTANTIATE_TEST_SUITE_P(Table, HostileInput, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<Hostile>& p) { return p.param.name; });

// A 100 KB line: the message echoes at most its first 200 bytes.
TEST(HostileInputMessages, LongLineIsTruncatedInTheMessage) {
  TempDir dir;
  const std::string value(100000, 'z');
  const std::string study = dir.Write("study.yaml", Mutate(20, "300 mm", value));
  const Outcome o = RunGuarded(dir, "validate " + study);
  EXPECT_EQ(o.exit_code, 2) << o.err.substr(0, 500);
  EXPECT_EQ(o.err.rfind(study + ":20:", 0), 0u) << o.err.substr(0, 500);
  EXPECT_NE(o.err.find("(truncated, 100000 bytes)"), std::string::npos) << o.err.substr(0, 500);
  EXPECT_LT(o.err.size(), 1500u);
}

// `compare RUN:EVAL_ID` with an id beyond any integer names it.
TEST(HostileInputMessages, EvaluationIdOutOfRange) {
  TempDir dir;
  fs::create_directories(dir.File("sweep"));
  const Outcome o = RunGuarded(dir, "compare " + dir.File("sweep") + ":99999999999 " + dir.File("sweep") +
                                         " --format json");
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_NE(o.err.find("evaluation id 99999999999 is out of range"), std::string::npos) << o.err;
}

// Matrix Market headers that once allocated petabytes or overflowed: refused
// before anything is reserved.
TEST(HostileInputLimits, MatrixMarketHeadersAreBounded) {
  TempDir dir;
  const std::string big =
      dir.Write("big.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 99999999999999\n");
  const std::string arr =
      dir.Write("arr.mtx", "%%MatrixMarket matrix array real general\n4294967296 4294967296\n");
  for (const auto& [file, what] : {std::pair<std::string, std::string>{big, "bad entry count"},
                                   {arr, "bad matrix size"}}) {
    try {
      ReadMatrixMarket(file);
      ADD_FAILURE() << file << " was read";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(file + ":2: " + what), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ReadMatrixMarket("/dev/zero"), std::invalid_argument);
}

// The limits themselves, in process: a bomb just below the node limit loads
// (the limit does not refuse real studies), just above it does not.
TEST(HostileInputLimits, NodeLimitSitsBetweenFiveAndSixLevelsOfNine) {
  // Level k has 9^(k+1) leaves; five levels hold 9^6 = 531441 > 200000 nodes.
  EXPECT_NO_THROW(LoadConfigString(AliasBomb(4), "bomb.yaml", "."));  // 59049 leaves
  try {
    LoadConfigString(AliasBomb(5), "bomb.yaml", ".");
    ADD_FAILURE() << "an alias bomb of 9^6 leaves loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 200000 nodes"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ambsynth
