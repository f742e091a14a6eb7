// Bad input, table-driven: every malformed study is rejected by both
// `ambsynth run` and `ambsynth validate` with exit code 2 and one message
//   FILE:LINE:COL: error: <what> (key 'k', value 'v')
// that names the right line, the key and the offending value; `run` leaves no
// run directory and no staging directory behind.
//
// Most cases are a one-place mutation of the valid base study
// tests/study/data/bad_input_base.yaml (line numbers below refer to it; the
// mutation asserts that the replaced text is on that line, so a drifting base
// fails loudly). Its model: shaft = nodes 1-11 (1 + 6 + 4 elements), housing =
// nodes 12-14 (1 + 2 elements), so 14 nodes; springs brgA, brgB, mount.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "testutil/testutil.h"

namespace ambsynth {
namespace {

namespace fs = std::filesystem;
using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

constexpr const char* kCommandLine = "<command line>";

struct BadCase {
  std::string name;
  // Input: a mutation of the base study (replace `old_text`, which must start
  // on line `edit_line`, by `new_text`), or a whole study text.
  int edit_line = 0;
  std::string old_text, new_text;
  bool whole_text = false;
  std::string text;
  std::string component;  ///< fixture under tests/study/data, copied next to the study
  std::string set;        ///< one --set assignment
  // Expected error.
  std::string error_file;  ///< "" = the study file; kCommandLine; or relative to the study dir
  int line = 0;            ///< 1-based; 0 for kCommandLine
  std::string message;     ///< substring of the message
  std::string key;         ///< named as (key 'k' ...); "" when the error has no key
  std::string value;       ///< named as value 'v'; "" when the error has no value

  BadCase& Error(int l, std::string msg, std::string k, std::string v) {
    line = l;
    message = std::move(msg);
    key = std::move(k);
    value = std::move(v);
    return *this;
  }
  BadCase& InFile(std::string f) {
    error_file = std::move(f);
    return *this;
  }
  BadCase& WithComponent(std::string c) {
    component = std::move(c);
    return *this;
  }
};

BadCase Edit(std::string name, int line, std::string old_text, std::string new_text) {
  BadCase c;
  c.name = std::move(name);
  c.edit_line = line;
  c.old_text = std::move(old_text);
  c.new_text = std::move(new_text);
  return c;
}

BadCase Text(std::string name, std::string text) {
  BadCase c;
  c.name = std::move(name);
  c.whole_text = true;
  c.text = std::move(text);
  return c;
}

BadCase Set(std::string name, std::string assignment) {
  BadCase c;
  c.name = std::move(name);
  c.set = std::move(assignment);
  c.error_file = kCommandLine;
  return c;
}

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

const std::vector<BadCase>& Cases() {
  static const std::vector<BadCase> cases = {
      // ---- Keys --------------------------------------------------------------
      Edit("UnknownKeyWithHint", 17, "spinning: true", "spining: true")
          .Error(17, "body: unknown key; did you mean 'spinning'?", "spining", "true"),
      Edit("MisspelledRequiredKey", 20, "length: 300 mm", "lenght: 300 mm")
          .Error(20, "unknown key; did you mean the required key 'length'?", "lenght", "300 mm"),
      Edit("UnknownAnalysisWithHint", 74, "campbell:", "campbel:")
          .Error(74, "analyses: unknown key; did you mean 'campbell'?", "campbel", "{...}"),
      // Line 8 becomes blank; the error is at the material's mapping (line 7).
      Edit("MissingRequiredKey", 8, "E: 211 GPa", "")
          .Error(7, "material: missing required key", "E", ""),
      Edit("DuplicateKey", 24, "elements: 6", "elements: 6\n          elements: 3")
          .Error(25, "duplicate key", "elements", "3"),
      // ---- Units and numbers -------------------------------------------------
      Edit("MisspelledUnit", 21, "20 mm", "2 mmm")
          .Error(21, "unknown unit 'mmm'", "outer_diameter", "2 mmm"),
      Edit("MisspelledSpeedUnit", 75, "to: 20000 rpm", "to: 20000 rmp")
          .Error(75, "unknown unit 'rmp'", "to", "20000 rmp"),
      Edit("WrongDimension", 21, "20 mm", "2 kg")
          .Error(21, "expected a length (m), got a value in [kg]", "outer_diameter", "2 kg"),
      Edit("MalformedNumber", 8, "211 GPa", "GPa").Error(8, "malformed number", "E", "GPa"),
      Edit("MalformedUnitExponent", 10, "7810 kg/m^3", "7810 kg/m^")
          .Error(10, "malformed exponent", "density", "7810 kg/m^"),
      Edit("NegativeLength", 20, "300 mm", "-300 mm")
          .Error(20, "must be positive", "length", "-300 mm"),
      Edit("ZeroElements", 24, "elements: 6", "elements: 0")
          .Error(24, "must be at least 1", "elements", "0"),
      Edit("NonIntegerElements", 24, "elements: 6", "elements: six")
          .Error(24, "expected an integer", "elements", "six"),
      Edit("InnerNotBelowOuterDiameter", 22, "5 mm", "20 mm")
          .Error(22, "must be smaller than outer_diameter", "inner_diameter", "20 mm"),
      Edit("PoissonRatioOutOfRange", 9, "nu: 0.3", "nu: 0.5")
          .Error(9, "Poisson's ratio must lie in (-1, 0.5)", "nu", "0.5"),
      Edit("BadChoice", 18, "consistent", "lumpd")
          .Error(18, "must be one of consistent, lumped; did you mean 'lumped'?", "mass", "lumpd"),
      Edit("BadBool", 17, "true", "ture").Error(17, "expected true or false", "spinning", "ture"),
      Edit("GridWithoutPoints", 75, "points: 5", "points: 0")
          .Error(75, "must be at least 1", "points", "0"),
      // ---- References ----------------------------------------------------------
      Edit("DiskNodeOutOfRange", 38, "node: 7", "node: 15")
          .Error(38, "node number out of range (the model has nodes 1-14)", "node", "15"),
      Edit("SpringToNodeZero", 53, "to: 12", "to: 0")
          .Error(53, "node number out of range (the model has nodes 1-14)", "to", "0"),
      Edit("ConstraintNodeOutOfRange", 65, "node: 12", "node: 99")
          .Error(65, "node number out of range", "node", "99"),
      // 2^32 + 1 must not wrap around to node 1.
      Edit("NodeNumberOverflow", 52, "node: 1", "node: 4294967297")
          .Error(52, "integer out of range", "node", "4294967297"),
      Edit("MissingMaterialWithHint", 23, "material: steel", "material: steal")
          .Error(23, "unknown material; did you mean 'steel'?", "material", "steal"),
      Edit("MissingMaterial", 35, "aluminium", "titanium")
          .Error(35, "unknown material (define it under model.materials)", "material", "titanium"),
      Edit("SpringNodeToItself", 58, "to: 14", "to: 11")
          .Error(58, "a spring cannot connect a node to itself", "to", "11"),
      Edit("UnknownConstraintDof", 66, "[a, b]", "[a, z]")
          .Error(66, "unknown dof (expected x, y, a or b)", "dofs", "z"),
      Edit("UcsMapUnknownSpring", 80, "[brgA, brgB]", "[brgA, brgC]")
          .Error(80, "analyses.ucs_map: no spring of that name", "springs", "brgC"),
      // ---- Duplicates ----------------------------------------------------------
      Edit("DuplicateBodyName", 29, "name: housing", "name: shaft")
          .Error(29, "duplicate body name", "name", "shaft"),
      Edit("DuplicateMaterialName", 11, "name: aluminium", "name: steel")
          .Error(11, "duplicate material name", "name", "steel"),
      Edit("DuplicateSpringName", 56, "name: brgB", "name: brgA")
          .Error(56, "duplicate spring name", "name", "brgA"),
      // ---- Cross-checks --------------------------------------------------------
      Edit("CheckModesAboveModes", 69, "check_modes: 20", "check_modes: 50")
          .Error(69, "must not exceed 'modes'", "check_modes", "50"),
      // Removes lines 74-76 (campbell); critical_speeds moves from line 77 to 74.
      Edit("CriticalSpeedsWithoutCampbell", 74,
           "  campbell:\n    speeds: {from: 0 rpm, to: 20000 rpm, points: 5}\n"
           "    max_frequency: 500 Hz\n",
           "")
          .Error(74, "analyses.critical_speeds needs analyses.campbell", "critical_speeds", ""),
      Text("AllDofsFixed",
           "study: {name: fixed}\n"
           "model:\n"
           "  materials: [{name: steel, E: 211 GPa, nu: 0.3, density: 7810 kg/m^3}]\n"
           "  bodies:\n"
           "    - name: shaft\n"
           "      sections: [{length: 1 m, outer_diameter: 10 mm, material: steel, elements: 1}]\n"
           "  constraints:\n"
           "    - {node: 1, type: fixed}\n"
           "    - {node: 2, type: fixed}\n"
           "analyses:\n"
           "  modal: {speed: 0 rpm}\n")
          .Error(7, "the constraints leave no free DOF", "constraints", ""),
      // ---- YAML syntax ---------------------------------------------------------
      Edit("YamlSyntaxError", 22, "inner_diameter: 5 mm", "inner_diameter: 5 mm: 3")
          .Error(22, "YAML syntax error", "", "inner_diameter: 5 mm: 3"),
      Edit("YamlTabIndentation", 21, "  outer_diameter", "\touter_diameter")
          .Error(21, "YAML syntax error", "", "outer_diameter: 20 mm"),
      // The value of an empty file is the file itself (see the test body).
      Text("EmptyStudyFile", "").Error(1, "study file is empty", "", "<study>"),
      // ---- Includes ------------------------------------------------------------
      Edit("IncludeOfMissingFile", 4, "model:", "model:\n  include: components/missing.yaml")
          .Error(5, "cannot open included file", "include", "components/missing.yaml"),
      // The error is in the included component, at its line 3.
      Edit("ErrorInsideIncludedFile", 25, "- length: 200 mm",
           "- include: components/bad_section.yaml\n          length: 200 mm")
          .WithComponent("components/bad_section.yaml")
          .InFile("components/bad_section.yaml")
          .Error(3, "got a value in [m^-2 kg]", "added_mass_per_length", "0.5 kg/m^2"),
      // ---- --set overrides -----------------------------------------------------
      Set("SetNonExistentPath", "model.bodys.0.name=x")
          .Error(0, "unknown key; did you mean 'bodies'?", "bodys", "{...}"),
      Set("SetUnknownListElement", "model.springs.brgC.k=1e6")
          .Error(0, "'brgC' is not an index or element name of the list 'model.springs'", "--set",
                 "model.springs.brgC.k"),
      Set("SetThroughScalar", "study.name.x=1")
          .Error(0, "'study.name' is a scalar", "--set", "study.name.x"),
      Set("SetIndexOverflow", "model.bodies.99999999999999999999.name=x")
          .Error(0, "is not an index or element name", "--set",
                 "model.bodies.99999999999999999999.name"),
      Set("SetWithoutValue", "model.name")
          .Error(0, "--set expects PATH=VALUE", "--set", "model.name"),
      Set("SetBadUnit", "model.springs.brgA.k=100 lbf/inn")
          .Error(0, "unknown unit 'inn'", "k", "100 lbf/inn"),
      Set("SetNegativeLength", "model.bodies.shaft.sections.1.length=-2 mm")
          .Error(0, "must be positive", "length", "-2 mm"),
  };
  return cases;
}

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The study text of a case; fails the test when the mutation does not apply.
std::string StudyText(const BadCase& c) {
  if (c.whole_text) return c.text;
  std::string text = ReadText(SourcePath("tests/study/data/bad_input_base.yaml"));
  if (c.edit_line == 0) return text;
  size_t begin = 0;
  for (int i = 1; i < c.edit_line; ++i) {
    begin = text.find('\n', begin);
    if (begin == std::string::npos) {
      ADD_FAILURE() << "base study has no line " << c.edit_line;
      return text;
    }
    ++begin;
  }
  const size_t end = text.find('\n', begin);
  const size_t at = text.find(c.old_text, begin);
  if (at == std::string::npos || at >= end) {
    ADD_FAILURE() << "line " << c.edit_line << " of the base study does not contain '" << c.old_text
                  << "': " << text.substr(begin, end - begin);
    return text;
  }
  return text.substr(0, at) + c.new_text + text.substr(at + c.old_text.size());
}

// "(key 'k', value 'v')" as errors.cc renders it.
std::string KeyValueText(const std::string& key, const std::string& value) {
  if (!key.empty() && !value.empty()) return "(key '" + key + "', value '" + value + "')";
  if (!key.empty()) return "(key '" + key + "')";
  if (!value.empty()) return "(value '" + value + "')";
  return "";
}

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitsWithCode2NamingLineAndValueAndWritesNothing) {
  const BadCase& c = GetParam();
  TempDir dir;
  const std::string study = dir.Write("study.yaml", StudyText(c));
  if (!c.component.empty())
    dir.Write(c.component, ReadText(SourcePath("tests/study/data/" + c.component)));
  const std::string set = c.set.empty() ? "" : " --set " + Quote(c.set);
  const std::string run_dir = dir.File("run");

  const auto run = RunCli("run " + Quote(study) + " --out " + Quote(run_dir) + set);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(run.out, "") << "run printed a result path";

  // Location: FILE:LINE:COL: error: (or "<command line>: error:").
  const std::string& err = run.err;
  if (c.error_file == kCommandLine) {
    EXPECT_NE(err.find(std::string(kCommandLine) + ": error: "), std::string::npos) << err;
  } else {
    const std::string file = c.error_file.empty() ? study : dir.File(c.error_file);
    const std::string prefix = file + ":" + std::to_string(c.line) + ":";
    const size_t at = err.find(prefix);
    ASSERT_NE(at, std::string::npos) << "expected '" << prefix << "COL: error:' in: " << err;
    size_t p = at + prefix.size();
    const size_t digits = p;
    while (p < err.size() && std::isdigit(static_cast<unsigned char>(err[p]))) ++p;
    EXPECT_GT(p, digits) << "no column after " << prefix << " in: " << err;
    EXPECT_EQ(err.compare(p, 9, ": error: "), 0) << err;
  }
  EXPECT_NE(err.find(c.message), std::string::npos) << "message '" << c.message << "' in: " << err;
  const std::string value = c.value == "<study>" ? study : c.value;
  EXPECT_NE(err.find(KeyValueText(c.key, value)), std::string::npos)
      << "expected " << KeyValueText(c.key, value) << " in: " << err;
  if (!value.empty()) {
    EXPECT_NE(err.find(value), std::string::npos) << err;
  }

  // Nothing written: no run directory, no staging directory, no other file.
  EXPECT_FALSE(fs::exists(run_dir));
  std::set<std::string> expected_entries = {"study.yaml"};
  if (!c.component.empty()) expected_entries.insert(fs::path(c.component).begin()->string());
  for (const auto& e : fs::directory_iterator(dir.path())) {
    const std::string entry = e.path().filename().string();
    EXPECT_EQ(entry.rfind(".run.partial-", 0), std::string::npos) << "staging dir left: " << entry;
    EXPECT_TRUE(expected_entries.count(entry)) << "unexpected entry left behind: " << entry;
  }

  // `validate` rejects it the same way.
  const auto val = RunCli("validate " + Quote(study) + set);
  EXPECT_EQ(val.exit_code, 2) << val.err;
  EXPECT_EQ(val.out, "");
  EXPECT_EQ(val.err, run.err);
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<BadCase>& param_info) {
                           return param_info.param.name;
                         });

TEST(BadInputTable, HasAtLeast18DistinctCases) {
  std::set<std::string> names;
  for (const auto& c : Cases()) EXPECT_TRUE(names.insert(c.name).second) << c.name;
  EXPECT_GE(names.size(), 18u);
}

// The base study itself is valid, so each failure above is its mutation's.
TEST(BadInputTable, BaseStudyIsValid) {
  const auto r = RunCli("validate " + Quote(SourcePath("tests/study/data/bad_input_base.yaml")));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "ok: study 'badbase': 14 nodes, 56 DOF, 2 bodies\n");
}

}  // namespace
}  // namespace ambsynth
