// The study-config tree: includes, --set overrides, "did you mean" hints and
// source marks; and the CLI round trip (`validate`, `run` -> summary.json).
//
// Fixtures (tests/study/data/include/):
//   study.yaml            study; model = include components/rotor.yaml + name override
//   components/rotor.yaml 1 m x 10 mm steel beam, 40 elements -> 41 nodes, 164 DOF;
//                         its material item includes ../materials/steel.yaml
//   materials/steel.yaml  E 211 GPa, nu 0.3, density 7810 kg/m^3
//   merge/base.yaml       {a: 1, nested: {x: 1, y: 2}, list: [1, 2, 3]}
//   cycle_a.yaml -> cycle_b.yaml -> cycle_a.yaml
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ambsynth/core/errors.h"
#include "ambsynth/core/units.h"
#include "ambsynth/study/config_tree.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

namespace fs = std::filesystem;
using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

std::string DataDir() { return SourcePath("tests/study/data/include"); }
std::string StudyFile() { return DataDir() + "/study.yaml"; }

// Follows a dotted path of keys and 0-based indices; fails on a miss.
const ConfigNode& At(const ConfigNode& root, const std::string& path) {
  const ConfigNode* n = &root;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (n->IsSeq()) {
      const size_t i = std::stoul(part);
      if (i >= n->items().size()) throw std::out_of_range(path + ": index " + part);
      n = &n->items()[i];
    } else {
      n = n->Find(part);
      if (!n) throw std::out_of_range(path + ": no key " + part);
    }
  }
  return *n;
}

std::string ScalarAt(const ConfigNode& root, const std::string& path) {
  const ConfigNode& n = At(root, path);
  EXPECT_TRUE(n.IsScalar()) << path;
  return n.scalar();
}

// Runs `f`, expects an InputError and returns it.
template <typename F>
InputError ExpectInputError(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return InputError(SourceMark{}, "none");
}

// ---- Includes --------------------------------------------------------------

TEST(ConfigInclude, IncludingMappingOverridesIncludedKeysRecursively) {
  const ConfigNode root = LoadConfigString(
      "include: merge/base.yaml\n"
      "nested: {y: 20, z: 30}\n"
      "list: [9]\n"
      "b: 2\n",
      "inline.yaml", DataDir());
  ASSERT_TRUE(root.IsMap());
  EXPECT_EQ(root.Find("include"), nullptr) << "the include key itself is consumed";
  EXPECT_EQ(ScalarAt(root, "a"), "1");          // only in the included file
  EXPECT_EQ(ScalarAt(root, "b"), "2");          // only in the including mapping
  EXPECT_EQ(ScalarAt(root, "nested.x"), "1");   // nested mappings merge key by key
  EXPECT_EQ(ScalarAt(root, "nested.y"), "20");  // ... the including side wins
  EXPECT_EQ(ScalarAt(root, "nested.z"), "30");
  // A list is a value, not merged: the including list replaces the included one.
  ASSERT_EQ(At(root, "list").items().size(), 1u);
  EXPECT_EQ(ScalarAt(root, "list.0"), "9");
  // Marks tell which side each value came from.
  EXPECT_EQ(At(root, "nested.x").mark().file, DataDir() + "/merge/base.yaml");
  EXPECT_EQ(At(root, "nested.x").mark().line, 4);
  EXPECT_EQ(At(root, "nested.y").mark().file, "inline.yaml");
  EXPECT_EQ(At(root, "nested.y").mark().line, 2);
}

TEST(ConfigInclude, NestedIncludesResolveRelativeToTheIncludingFile) {
  const ConfigNode root = LoadConfigFile(StudyFile());
  // study.yaml -> components/rotor.yaml -> ../materials/steel.yaml
  EXPECT_EQ(ScalarAt(root, "model.name"), "ffbeam-overridden");
  EXPECT_EQ(ScalarAt(root, "model.materials.0.name"), "steel");
  EXPECT_EQ(ScalarAt(root, "model.materials.0.E"), "211 GPa");
  EXPECT_EQ(ScalarAt(root, "model.bodies.0.sections.0.elements"), "40");
  EXPECT_EQ(At(root, "model").Find("include"), nullptr);
}

TEST(ConfigInclude, MarksOfIncludedNodesPointIntoTheIncludedFile) {
  const ConfigNode root = LoadConfigFile(StudyFile());
  // materials/steel.yaml line 5 is "density: 7810 kg/m^3": value at column 10.
  const SourceMark& density = At(root, "model.materials.0.density").mark();
  EXPECT_EQ(density.file, DataDir() + "/materials/steel.yaml");
  EXPECT_EQ(density.line, 5);
  EXPECT_EQ(density.col, 10);
  // components/rotor.yaml line 6 is "  - name: shaft": value at column 11.
  const SourceMark& body = At(root, "model.bodies.0.name").mark();
  EXPECT_EQ(body.file, DataDir() + "/components/rotor.yaml");
  EXPECT_EQ(body.line, 6);
  EXPECT_EQ(body.col, 11);
  // The override stays in the study: line 7 is "  name: ffbeam-overridden".
  const SourceMark& name = At(root, "model.name").mark();
  EXPECT_EQ(name.file, StudyFile());
  EXPECT_EQ(name.line, 7);
  EXPECT_EQ(name.col, 9);
}

TEST(ConfigInclude, ErrorInAnIncludedFileNamesThatFile) {
  // A copy of study.yaml whose components/rotor.yaml takes its material from
  // mat.yaml, where line 2 has a wrong unit: the typed parse reports mat.yaml:2.
  TempDir dir;
  dir.Write("mat.yaml", "name: steel\nE: 211 GPA\nnu: 0.3\n");
  const std::string study = dir.Write("s.yaml", ReadText(StudyFile()));
  dir.Write(
      "components/rotor.yaml",
      "name: r\n"
      "materials:\n"
      "  - include: ../mat.yaml\n"
      "    density: 7810 kg/m^3\n"
      "bodies:\n"
      "  - {name: shaft, sections: [{length: 1 m, outer_diameter: 10 mm, material: steel}]}\n");
  const InputError e = ExpectInputError([&] { LoadStudy(study); });
  EXPECT_EQ(e.mark().file, dir.File("mat.yaml"));
  EXPECT_EQ(e.mark().line, 2);
  EXPECT_EQ(e.key(), "E");
  EXPECT_EQ(e.value(), "211 GPA");
  EXPECT_NE(e.message().find("unknown unit 'GPA'"), std::string::npos) << e.what();
}

TEST(ConfigInclude, CycleIsAnErrorAtTheIncludeThatClosesIt) {
  const InputError e = ExpectInputError([] { LoadConfigFile(DataDir() + "/cycle_a.yaml"); });
  EXPECT_NE(e.message().find("include cycle"), std::string::npos) << e.what();
  // cycle_b.yaml line 2 is "  include: cycle_a.yaml" (value at column 12).
  EXPECT_EQ(e.mark().file, DataDir() + "/cycle_b.yaml");
  EXPECT_EQ(e.mark().line, 2);
  EXPECT_EQ(e.mark().col, 12);
  EXPECT_NE(e.value().find("cycle_a.yaml"), std::string::npos);
}

TEST(ConfigInclude, SelfIncludeIsACycle) {
  TempDir dir;
  const std::string f = dir.Write("self.yaml", "x: 1\nsub:\n  include: self.yaml\n");
  const InputError e = ExpectInputError([&] { LoadConfigFile(f); });
  EXPECT_NE(e.message().find("include cycle"), std::string::npos) << e.what();
  EXPECT_EQ(e.mark().line, 3);
}

TEST(ConfigInclude, MissingIncludedFileIsAnErrorAtTheIncludeLine) {
  const InputError e = ExpectInputError(
      [] { LoadConfigString("a: 1\nb:\n  include: nowhere/none.yaml\n", "s.yaml", DataDir()); });
  EXPECT_EQ(e.mark().file, "s.yaml");
  EXPECT_EQ(e.mark().line, 3);
  EXPECT_EQ(e.key(), "include");
  EXPECT_EQ(e.value(), "nowhere/none.yaml");
}

TEST(ConfigInclude, IncludedFileMustBeAMapping) {
  TempDir dir;
  dir.Write("list.yaml", "[1, 2]\n");
  const InputError e = ExpectInputError(
      [&] { LoadConfigString("m:\n  include: list.yaml\n", "s.yaml", dir.path()); });
  EXPECT_NE(e.message().find("not a mapping"), std::string::npos) << e.what();
  EXPECT_EQ(e.mark().line, 2);
}

// ---- YAML-level errors -------------------------------------------------------

TEST(ConfigTree, YamlSyntaxErrorHasLineAndTheLineText) {
  const InputError e = ExpectInputError([] { LoadConfigString("a: 1\nb: c: d\n", "s.yaml"); });
  EXPECT_EQ(e.mark().file, "s.yaml");
  EXPECT_EQ(e.mark().line, 2);
  EXPECT_GT(e.mark().col, 0);
  EXPECT_EQ(e.value(), "b: c: d");
}

TEST(ConfigTree, DuplicateKeyIsAnError) {
  const InputError e = ExpectInputError([] { LoadConfigString("a: 1\nb: 2\na: 3\n", "s.yaml"); });
  EXPECT_EQ(e.mark().line, 3);
  EXPECT_EQ(e.mark().col, 1);
  EXPECT_EQ(e.key(), "a");
  EXPECT_EQ(e.value(), "3");
}

TEST(ConfigTree, NullListItemKeepsItsPosition) {
  // "harmonics: [1, ~]": the null item "~" is at line 1, column 16.
  const ConfigNode root = LoadConfigString("harmonics: [1, ~]\n", "s.yaml");
  const ConfigNode& item = At(root, "harmonics.1");
  EXPECT_EQ(item.mark().file, "s.yaml");
  EXPECT_EQ(item.mark().line, 1);
  EXPECT_EQ(item.mark().col, 16);
}

// ---- --set overrides -----------------------------------------------------------

TEST(ConfigOverride, ByIndexReplacesTheScalarAndMarksTheCommandLine) {
  ConfigNode root = LoadConfigFile(StudyFile());
  ApplyOverride(&root, "model.bodies.0.sections.0.elements=10");
  const ConfigNode& n = At(root, "model.bodies.0.sections.0.elements");
  EXPECT_EQ(n.scalar(), "10");
  EXPECT_EQ(n.mark().file, "<command line>");
  EXPECT_EQ(n.mark().ToString(), "<command line>");
  // Siblings are untouched.
  EXPECT_EQ(ScalarAt(root, "model.bodies.0.sections.0.length"), "1 m");
}

TEST(ConfigOverride, ByElementName) {
  ConfigNode root = LoadConfigFile(StudyFile());
  ApplyOverride(&root, "model.bodies.shaft.spinning=false");
  ApplyOverride(&root, "model.materials.steel.density", "8000 kg/m^3");
  EXPECT_EQ(ScalarAt(root, "model.bodies.0.spinning"), "false");
  EXPECT_EQ(ScalarAt(root, "model.materials.0.density"), "8000 kg/m^3");
}

TEST(ConfigOverride, WildcardSetsEveryElement) {
  ConfigNode root = LoadConfigString(
      "bearings:\n  - {name: a, turns: 100, gap: 1}\n  - {name: b, turns: 120}\n", "w.yaml");
  ApplyOverride(&root, "bearings.*.turns=90");
  EXPECT_EQ(ScalarAt(root, "bearings.0.turns"), "90");
  EXPECT_EQ(ScalarAt(root, "bearings.1.turns"), "90");
  EXPECT_EQ(ScalarAt(root, "bearings.0.gap"), "1");
  // A mapping's values too; an empty one, or a wildcard ending on a mapping,
  // is an error naming the path.
  ConfigNode m = LoadConfigString("q: {x: 1, y: 2}\nempty: []\n", "m.yaml");
  ApplyOverride(&m, "q.*=3");
  EXPECT_EQ(ScalarAt(m, "q.x"), "3");
  EXPECT_EQ(ScalarAt(m, "q.y"), "3");
  EXPECT_EQ(ExpectInputError([&] { ApplyOverride(&m, "empty.*.k=1"); }).value(), "empty.*.k");
  EXPECT_EQ(ExpectInputError([&] { ApplyOverride(&root, "bearings.*=1"); }).value(), "bearings.*");
}

TEST(ConfigOverride, ValueMayContainEquals) {
  ConfigNode root = LoadConfigFile(StudyFile());
  ApplyOverride(&root, "study.description=a=b");
  EXPECT_EQ(ScalarAt(root, "study.description"), "a=b");
}

TEST(ConfigOverride, CreatesMissingKeysAndMappings) {
  ConfigNode root = LoadConfigFile(StudyFile());
  ASSERT_EQ(At(root, "model.bodies.0").Find("mass"), nullptr);
  ApplyOverride(&root, "model.bodies.shaft.mass=lumped");
  EXPECT_EQ(ScalarAt(root, "model.bodies.0.mass"), "lumped");
  EXPECT_EQ(ParseStudy(root, StudyFile()).model.bodies[0].mass_model, MassModel::kLumped);

  // A missing intermediate mapping is created ...
  ASSERT_EQ(root.Find("numerics"), nullptr);
  ApplyOverride(&root, "numerics.modes=12");
  EXPECT_EQ(ParseStudy(root, StudyFile()).numerics.modes, 12);

  // ... and a misspelt one is rejected by the schema, at the command line.
  ApplyOverride(&root, "numerix.modes=12");
  const InputError e = ExpectInputError([&] { ParseStudy(root, StudyFile()); });
  EXPECT_EQ(e.mark().file, "<command line>");
  EXPECT_EQ(e.key(), "numerix");
  EXPECT_NE(e.message().find("did you mean 'numerics'?"), std::string::npos) << e.what();
}

TEST(ConfigOverride, RejectsAPathThroughAScalar) {
  ConfigNode root = LoadConfigFile(StudyFile());
  const InputError e = ExpectInputError([&] { ApplyOverride(&root, "study.name.x=1"); });
  EXPECT_EQ(e.mark().file, "<command line>");
  EXPECT_EQ(e.value(), "study.name.x");
  EXPECT_NE(e.message().find("'study.name' is a scalar"), std::string::npos) << e.what();
  EXPECT_EQ(ScalarAt(root, "study.name"), "ffbeam_inc") << "a failed override changes nothing";
}

TEST(ConfigOverride, RejectsBadPaths) {
  ConfigNode root = LoadConfigFile(StudyFile());
  struct Bad {
    const char* assignment;
    const char* message;
  };
  for (const Bad& b : {
           Bad{"model.bodies.1.name=x", "'1' is not an index or element name"},
           Bad{"model.bodies.rotor.name=x", "'rotor' is not an index or element name"},
           Bad{"model.bodies.99999999999999999999.name=x", "is not an index or element name"},
           Bad{"model.bodies=x", "names a mapping or list, not a scalar"},
           Bad{"model..name=x", "empty segment"},
           Bad{"model.name", "--set expects PATH=VALUE"},
           Bad{"=x", "--set expects PATH=VALUE"},
       }) {
    const InputError e = ExpectInputError([&] { ApplyOverride(&root, b.assignment); });
    EXPECT_EQ(e.mark().file, "<command line>") << b.assignment;
    EXPECT_EQ(e.key(), "--set") << b.assignment;
    EXPECT_NE(e.message().find(b.message), std::string::npos) << b.assignment << ": " << e.what();
  }
}

TEST(ConfigOverride, LoadStudyAppliesOverridesInOrder) {
  const Study st = LoadStudy(StudyFile(), {"model.bodies.shaft.sections.0.elements=7",
                                           "model.bodies.0.sections.0.elements=12"});
  ASSERT_EQ(st.model.bodies.size(), 1u);
  EXPECT_EQ(st.model.bodies[0].sections[0].elements, 12);  // the last one wins
  EXPECT_EQ(st.model.NodeCount(), 13);                     // 1 + 12 elements
}

// ---- Did you mean --------------------------------------------------------------

TEST(ConfigHints, EditDistance) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("length", "length"), 0);
  EXPECT_EQ(EditDistance("lenght", "length"), 2);  // a transposition is two edits
  EXPECT_EQ(EditDistance("Length", "length"), 0);  // case-insensitive
}

TEST(ConfigHints, ClosestMatch) {
  const std::vector<std::string> keys = {"length", "outer_diameter", "inner_diameter", "material",
                                         "elements"};
  EXPECT_EQ(ClosestMatch("lenght", keys), "length");
  EXPECT_EQ(ClosestMatch("outer_diametr", keys), "outer_diameter");
  EXPECT_EQ(ClosestMatch("materal", keys), "material");
  EXPECT_EQ(ClosestMatch("ELEMENTS", keys), "elements");
  EXPECT_EQ(ClosestMatch("speeds", keys), "");  // nothing close
  EXPECT_EQ(ClosestMatch("x", {}), "");
  EXPECT_EQ(ClosestMatch("campbel", {"modal", "campbell", "critical_speeds", "ucs_map"}),
            "campbell");
}

TEST(ConfigHints, UnknownKeyInStudyGetsHint) {
  ConfigNode root = LoadConfigFile(StudyFile());
  ApplyOverride(&root, "model.bodies.shaft.spining=true");  // a new leaf with a typo
  const InputError e = ExpectInputError([&] { ParseStudy(root, StudyFile()); });
  EXPECT_EQ(e.key(), "spining");
  EXPECT_EQ(e.value(), "true");
  EXPECT_NE(e.message().find("did you mean 'spinning'?"), std::string::npos) << e.what();
  EXPECT_EQ(e.mark().file, "<command line>");
}

// ---- Typed result ---------------------------------------------------------------

TEST(StudyConfig, LoadsTypedValuesInSI) {
  const Study st = LoadStudy(StudyFile());
  EXPECT_EQ(st.name, "ffbeam_inc");
  EXPECT_EQ(st.model.name, "ffbeam-overridden");
  ASSERT_EQ(st.model.materials.size(), 1u);
  EXPECT_DOUBLE_EQ(st.model.materials[0].E, 211e9);
  EXPECT_DOUBLE_EQ(st.model.materials[0].G, 211e9 / (2.0 * 1.3));
  EXPECT_DOUBLE_EQ(st.model.materials[0].density, 7810.0);
  ASSERT_EQ(st.model.bodies.size(), 1u);
  EXPECT_TRUE(st.model.bodies[0].spinning);
  ASSERT_EQ(st.model.bodies[0].sections.size(), 1u);
  EXPECT_DOUBLE_EQ(st.model.bodies[0].sections[0].length, 1.0);
  EXPECT_DOUBLE_EQ(st.model.bodies[0].sections[0].outer_diameter, 0.010);
  EXPECT_EQ(st.model.NodeCount(), 41);  // 1 + 40 elements
  // campbell {from: 0 rpm, to: 20000 rpm, points: 5}: step 5000 rpm.
  ASSERT_EQ(st.campbell.speeds.size(), 5u);
  EXPECT_DOUBLE_EQ(st.campbell.speeds[1], RpmToRadPerSec(5000.0));
  EXPECT_DOUBLE_EQ(st.campbell.speeds[4], RpmToRadPerSec(20000.0));
  EXPECT_DOUBLE_EQ(st.campbell.max_frequency_hz, 500.0);
  EXPECT_TRUE(st.critical_speeds.enabled);
  EXPECT_EQ(st.critical_speeds.harmonics, std::vector<int>{1});
}

// A grid may mix ranges and values: a fine range where the response is
// sharp, a coarse one elsewhere; an end two ranges share is taken once.
TEST(StudyConfig, GridMixesRangesAndValues) {
  TempDir dir;
  const std::string f = dir.Write(
      "grid.yaml", "include: " + StudyFile() +
                       "\nanalyses:\n  campbell:\n    speeds: [{from: 0 rpm, to: 600 rpm, "
                       "points: 4}, {from: 600 rpm, to: 1000 rpm, points: 3}, 20000 rpm]\n");
  const Study st = LoadStudy(f);
  const std::vector<double> rpm = {0, 200, 400, 600, 800, 1000, 20000};
  ASSERT_EQ(st.campbell.speeds.size(), rpm.size());
  for (size_t k = 0; k < rpm.size(); ++k)
    EXPECT_NEAR(st.campbell.speeds[k], RpmToRadPerSec(rpm[k]), 1e-12) << k;
  // A base grid with a denser range merged in: 0-1000 rpm every 250 rpm, and
  // every 50 rpm over 400-600 rpm; the shared 500 rpm is taken once, and
  // `points` still sets the base grid.
  const std::string refined = dir.Write(
      "refined.yaml", "include: " + StudyFile() +
                          "\nanalyses:\n  campbell:\n    speeds: {from: 0 rpm, to: 1000 rpm, "
                          "points: 5, refine: [{from: 400 rpm, to: 600 rpm, points: 5}]}\n");
  const std::vector<double> want = {0, 250, 400, 450, 500, 550, 600, 750, 1000};
  const Study rs = LoadStudy(refined);
  ASSERT_EQ(rs.campbell.speeds.size(), want.size());
  for (size_t k = 0; k < want.size(); ++k)
    EXPECT_NEAR(rs.campbell.speeds[k], RpmToRadPerSec(want[k]), 1e-12) << k;
  EXPECT_EQ(LoadStudy(refined, {"analyses.campbell.speeds.points=3"}).campbell.speeds.size(), 7u);
  // Still ascending as a whole.
  const std::string bad =
      dir.Write("bad.yaml", "include: " + StudyFile() +
                                "\nanalyses:\n  campbell:\n    speeds: [{from: 0 rpm, to: 600 rpm, "
                                "points: 4}, 300 rpm]\n");
  const auto r = RunCli("validate " + bad);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("values must be ascending"), std::string::npos) << r.err;
}

TEST(StudyConfig, ImperialSpringStiffness) {
  // bad_input_base.yaml: brgB has k: 5000 lbf/in = 5000 * 4.4482216152605 / 0.0254 N/m.
  const Study st = LoadStudy(SourcePath("tests/study/data/bad_input_base.yaml"));
  ASSERT_EQ(st.model.springs.size(), 3u);
  EXPECT_EQ(st.model.springs[1].name, "brgB");
  const double k = 5000 * 4.4482216152605 / 0.0254;
  EXPECT_NEAR(st.model.springs[1].k(0, 0), k, 1e-6 * k);
  EXPECT_NEAR(st.model.springs[1].k(1, 1), k, 1e-6 * k);
  EXPECT_EQ(st.model.springs[1].k(0, 1), 0.0);
  EXPECT_EQ(st.model.springs[2].node_j, -1);  // mount: to ground
  EXPECT_EQ(st.model.springs[0].node_j, 11);  // brgA: to node 12 (0-based 11)
}

// ---- CLI round trip ---------------------------------------------------------------

TEST(StudyCli, ValidatePrintsOkAndExitsZero) {
  const auto r = RunCli("validate '" + StudyFile() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // 41 nodes = 1 + 40 elements; 4 DOF per node.
  EXPECT_EQ(r.out, "ok: study 'ffbeam_inc': 41 nodes, 164 DOF, 1 bodies\n");
}

TEST(StudyCli, ValidateAppliesSet) {
  const auto r =
      RunCli("validate '" + StudyFile() + "' --set model.bodies.shaft.sections.0.elements=10");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "ok: study 'ffbeam_inc': 11 nodes, 44 DOF, 1 bodies\n");
}

TEST(StudyCli, RunWritesSummaryWithModelCounts) {
  TempDir dir;
  const std::string out = dir.File("run");
  const auto r = RunCli("run '" + StudyFile() + "' --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, out + "\n");
  ASSERT_TRUE(fs::exists(out + "/summary.json"));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().rfind(".run.partial-", 0), std::string::npos);
  const auto j = nlohmann::json::parse(ReadText(out + "/summary.json"));
  EXPECT_EQ(j["study"], "ffbeam_inc");
  EXPECT_EQ(j["model"]["name"], "ffbeam-overridden");
  EXPECT_EQ(j["model"]["nodes"], 41);      // 1 + 40 elements
  EXPECT_EQ(j["model"]["dof"], 164);       // 4 per node
  EXPECT_EQ(j["model"]["free_dof"], 164);  // no constraints
  EXPECT_EQ(j["model"]["states"], 328);    // 2 * DOF
  ASSERT_EQ(j["model"]["bodies"].size(), 1u);
  EXPECT_EQ(j["model"]["bodies"][0]["first_node"], 1);
  EXPECT_EQ(j["model"]["bodies"][0]["last_node"], 41);
  // Mass of the beam: rho * pi/4 * d^2 * L = 7810 * pi/4 * 0.01^2 * 1 kg.
  EXPECT_NEAR(j["model"]["bodies"][0]["mass_kg"].get<double>(), 7810 * kPi / 4 * 1e-4, 1e-9);
  EXPECT_EQ(j["overrides"].size(), 0u);
}

TEST(StudyCli, RunWithSetOnTwoBodies) {
  // bad_input_base.yaml: shaft 1 + 6 + 4 = 11 nodes, housing 1 + 2 = 3; the
  // --set makes the housing 1 + 5 = 6 nodes: 17 nodes, 68 DOF; the constraint
  // on node 12 fixes a and b, so 66 free DOF.
  TempDir dir;
  const std::string out = dir.File("run");
  const auto r = RunCli("run '" + SourcePath("tests/study/data/bad_input_base.yaml") + "' --out '" +
                        out + "' --set model.bodies.housing.sections.0.elements=5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadText(out + "/summary.json"));
  EXPECT_EQ(j["model"]["nodes"], 17);
  EXPECT_EQ(j["model"]["dof"], 68);
  EXPECT_EQ(j["model"]["free_dof"], 66);
  ASSERT_EQ(j["model"]["bodies"].size(), 2u);
  EXPECT_EQ(j["model"]["bodies"][0]["name"], "shaft");
  EXPECT_EQ(j["model"]["bodies"][0]["first_node"], 1);
  EXPECT_EQ(j["model"]["bodies"][0]["last_node"], 11);
  EXPECT_EQ(j["model"]["bodies"][1]["name"], "housing");
  EXPECT_EQ(j["model"]["bodies"][1]["first_node"], 12);
  EXPECT_EQ(j["model"]["bodies"][1]["last_node"], 17);
  ASSERT_EQ(j["overrides"].size(), 1u);
  EXPECT_EQ(j["overrides"][0], "model.bodies.housing.sections.0.elements=5");
  for (const char* f : {"modes.csv", "campbell.csv", "critical_speeds.csv", "ucs_map.csv"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
}

}  // namespace
}  // namespace ambsynth
