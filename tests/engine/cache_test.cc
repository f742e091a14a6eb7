// The evaluator cache (study/runner.h AnalysisCache): candidates that change
// only controller parameters reuse the structure and the closed-loop basis,
// a Kp or actuator change reuses the structure only, a shaft change nothing;
// and the results are bit-identical to a run without the cache (the cache
// holds the same values the run would compute, so this is exact equality).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "ambsynth/study/config_tree.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/amb_rig.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::SourcePath;

Study Candidate(const std::vector<std::string>& sets) {
  const std::string file = SourcePath("tests/study/data/bad_controller_base.yaml");
  ConfigNode root = LoadConfigFile(file);
  for (const auto& s : sets) ApplyOverride(&root, s);
  return ParseStudy(root, file);
}

void ExpectSameResults(const RunResults& a, const RunResults& b) {
  // The study runs the closed loop at 2 speeds and the harmonic response at 2.
  ASSERT_EQ(a.stability.size(), 2u);
  ASSERT_FALSE(a.harmonic.voltage.empty());
  ASSERT_EQ(a.stability.size(), b.stability.size());
  for (size_t i = 0; i < a.stability.size(); ++i) {
    EXPECT_EQ(a.stability[i].spectral_abscissa, b.stability[i].spectral_abscissa);
    EXPECT_EQ(a.stability[i].min_damping_ratio, b.stability[i].min_damping_ratio);
  }
  ASSERT_EQ(a.closed_campbell.points.size(), b.closed_campbell.points.size());
  for (size_t i = 0; i < a.closed_campbell.points.size(); ++i) {
    const auto& pa = a.closed_campbell.points[i].modes;
    const auto& pb = b.closed_campbell.points[i].modes;
    ASSERT_EQ(pa.size(), pb.size());
    for (size_t k = 0; k < pa.size(); ++k) EXPECT_EQ(pa[k].lambda, pb[k].lambda);
  }
  ASSERT_EQ(a.harmonic.voltage.size(), b.harmonic.voltage.size());
  for (size_t i = 0; i < a.harmonic.voltage.size(); ++i)
    EXPECT_EQ(a.harmonic.voltage[i].peak, b.harmonic.voltage[i].peak);
}

TEST(AnalysisCache, ControllerOnlyChangesReuseStructureAndBasis) {
  AnalysisCache cache;
  const std::vector<std::vector<std::string>> candidates = {
      {},                                                      // fills the cache
      {"controllers.0.kd=0.003"},                              // controller only: both hit
      {"controllers.0.notches.1X.q=5"},                        // controller only: both hit
      {"controllers.0.kp=2.5"},                                // basis stiffness changes
      {"model.bearings.left.actuator.turns=90"},               // actuator: basis stiffness changes
      {"model.bodies.shaft.sections.0.outer_diameter=52 mm"},  // structure changes
  };
  std::vector<AnalysisCache::Stats> after;
  for (const auto& sets : candidates) {
    const Study st = Candidate(sets);
    const RunResults cached = RunAnalyses(st, &cache);
    const RunResults plain = RunAnalyses(st);
    ExpectSameResults(cached, plain);
    after.push_back(cache.stats());
  }
  // Expected counts follow from the keys (runner.h): one structure and one
  // basis lookup per candidate.
  EXPECT_EQ(after[0].structure_misses, 1);
  EXPECT_EQ(after[0].basis_misses, 1);
  EXPECT_EQ(after[2].structure_hits, 2);
  EXPECT_EQ(after[2].basis_hits, 2);
  EXPECT_EQ(after[2].basis_misses, 1);
  EXPECT_EQ(after[3].structure_hits, 3);
  EXPECT_EQ(after[3].basis_misses, 2);
  EXPECT_EQ(after[4].structure_hits, 4);
  EXPECT_EQ(after[4].basis_misses, 3);
  EXPECT_EQ(after[5].structure_misses, 2);
  EXPECT_EQ(after[5].basis_misses, 4);
  // The whole model (bearings as equivalent springs) is reused likewise when
  // its springs are unchanged.
  EXPECT_GE(after[2].model_hits, 2);
}

// Every input of each cached computation is in its key: changing any one
// field changes the key (so the cache misses), and the encoding cannot be
// fooled by separators inside names.
TEST(CacheKey, EveryKeyedFieldChangesTheKey) {
  SpringSpec base;
  base.name = "left";
  base.node_i = 3;
  base.node_j = -1;
  base.k << 1e7, 1e3, 2e3, 1.1e7;
  base.c << 100, 1, 2, 110;
  base.k_tilt = 5;
  base.c_tilt = 0.5;
  const auto key = [](const SpringSpec& sp) { return CacheKey().Add("spring", sp); };
  std::vector<SpringSpec> changed(14, base);
  changed[0].name = "right";
  changed[1].node_i = 4;
  changed[2].node_j = 7;
  for (int i = 0; i < 4; ++i) {
    changed[3 + i].k(i / 2, i % 2) *= 1 + 1e-15;
    changed[7 + i].c(i / 2, i % 2) *= 1 + 1e-15;
  }
  changed[11].k_tilt = 6;
  changed[12].c_tilt = 0.6;
  changed[13].k(0, 0) = std::nextafter(base.k(0, 0), 1e300);  // the last bit
  for (size_t i = 0; i < changed.size(); ++i) EXPECT_NE(key(changed[i]), key(base)) << i;
  EXPECT_EQ(key(base), key(base));
  // Separators in values do not alias two different field lists.
  EXPECT_NE(CacheKey().Add("a", std::string("x;b=s:1:y")), CacheKey().Add("a", "x").Add("b", "y"));

  // The basis key: structure, every nominal spring, modes, check_modes, shift, band.
  const CacheKey structure = CacheKey().Add("structure", std::string("model text"));
  ClosedLoopModalOptions o;
  o.modes = 100;
  o.check_modes = 130;
  o.shift = 4e4;
  const CacheKey b0 = ClosedLoopBasisKey(structure, {base}, o, 2000.0);
  EXPECT_NE(
      ClosedLoopBasisKey(CacheKey().Add("structure", std::string("other")), {base}, o, 2000.0), b0);
  EXPECT_NE(ClosedLoopBasisKey(structure, {changed[3]}, o, 2000.0), b0);
  EXPECT_NE(ClosedLoopBasisKey(structure, {base, base}, o, 2000.0), b0);
  ClosedLoopModalOptions o2 = o;
  o2.modes = 101;
  EXPECT_NE(ClosedLoopBasisKey(structure, {base}, o2, 2000.0), b0);
  o2 = o;
  o2.check_modes = 131;
  EXPECT_NE(ClosedLoopBasisKey(structure, {base}, o2, 2000.0), b0);
  o2 = o;
  o2.shift = 4.1e4;
  EXPECT_NE(ClosedLoopBasisKey(structure, {base}, o2, 2000.0), b0);
  EXPECT_NE(ClosedLoopBasisKey(structure, {base}, o, 2001.0), b0);
}

// The model and structure keys of a study follow its parsed fields: a spring's
// damping changes the model key but not the structure key (the loop structure
// leaves the bearings' springs out); the short-element ratio changes both.
TEST(CacheKey, StudyKeysFollowTheParsedStudy) {
  const Study a = Candidate({});
  EXPECT_EQ(ModelKey(Candidate({})), ModelKey(a));
  const Study turns = Candidate({"model.bearings.left.actuator.turns=90"});
  EXPECT_EQ(StructureKey(turns), StructureKey(a));
  const Study shaft = Candidate({"model.bodies.shaft.sections.0.outer_diameter=52 mm"});
  EXPECT_NE(ModelKey(shaft), ModelKey(a));
  EXPECT_NE(StructureKey(shaft), StructureKey(a));
  Study ratio = a;
  ratio.model.short_element_ratio = 0.3;
  EXPECT_NE(ModelKey(ratio), ModelKey(a));
  EXPECT_NE(StructureKey(ratio), StructureKey(a));
}

}  // namespace
}  // namespace ambsynth

namespace ambsynth {
namespace {

// The plant key of the counted verdict (study/runner.h LoopPlantKey) changes
// with every bearing and digital field the loop assembly reads, and not with
// the controller's gains and filters (which the counter takes per design).
TEST(CacheKey, LoopPlantKeyFollowsThePlantOnly) {
  const testing::Rig r = testing::MakeRig();
  const CacheKey basis = CacheKey().Add("basis", std::string("b"));
  const auto key = [&](const ClosedLoopDefinition& d, bool sampled = false, double w = 100.0,
                       int m = 10) { return LoopPlantKey(basis, d, sampled, w, m); };
  const CacheKey k0 = key(r.def);
  std::vector<std::function<void(ClosedLoopDefinition*)>> plant = {
      [](ClosedLoopDefinition* d) { d->bearings[0].actuator.turns += 1; },
      [](ClosedLoopDefinition* d) { d->bearings[0].actuator.gap *= 1.01; },
      [](ClosedLoopDefinition* d) { d->bearings[0].actuator.pole_area *= 1.01; },
      [](ClosedLoopDefinition* d) { d->bearings[0].actuator.bias_current *= 1.01; },
      [](ClosedLoopDefinition* d) { d->bearings[0].actuator.winding.resistance = 0.81; },
      [](ClosedLoopDefinition* d) { d->bearings[0].actuator.eddy_current_corner = 1e4; },
      [](ClosedLoopDefinition* d) { d->bearings[0].amplifier.gain *= 1.01; },
      [](ClosedLoopDefinition* d) { d->bearings[0].amplifier.bandwidth_hz *= 1.01; },
      [](ClosedLoopDefinition* d) { d->bearings[0].amplifier.delay = 1e-5; },
      [](ClosedLoopDefinition* d) { d->bearings[0].sensor_x.gain *= 1.01; },
      [](ClosedLoopDefinition* d) { d->bearings[0].sensor_y.bandwidth_hz *= 1.01; },
      [](ClosedLoopDefinition* d) { d->bearings[0].sensor_x.angle = 0.1; },
      [](ClosedLoopDefinition* d) { d->bearings[0].frame_angle = 0.1; },
      [](ClosedLoopDefinition* d) { d->controllers[1].digital.sample_rate_hz = 1e4; },
      [](ClosedLoopDefinition* d) { d->controllers[0].digital.computation_delay = 1e-5; },
      [](ClosedLoopDefinition* d) { d->controllers[0].digital.anti_alias_hz = 3e3; },
  };
  for (size_t i = 0; i < plant.size(); ++i) {
    ClosedLoopDefinition d = r.def;
    plant[i](&d);
    EXPECT_NE(key(d), k0) << "plant field " << i;
  }
  EXPECT_NE(key(r.def, true), k0);
  EXPECT_NE(key(r.def, false, 101.0), k0);
  EXPECT_NE(key(r.def, false, 100.0, 11), k0);
  EXPECT_NE(LoopPlantKey(CacheKey().Add("basis", std::string("c")), r.def, false, 100.0, 10), k0);
  ClosedLoopDefinition gains = r.def;
  for (auto& c : gains.controllers) {
    c.kp *= 2;
    c.kd *= 2;
    c.tau_d *= 2;
    c.leads.push_back(LeadSpec{});
  }
  EXPECT_EQ(key(gains), k0);
}

}  // namespace
}  // namespace ambsynth
