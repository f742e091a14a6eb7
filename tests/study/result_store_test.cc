// The result store (study/result_store.h) and the optimisation goal
// (study/optimization_goal.h): the one schema and the one set of
// feasibility rules the engine and the report share. Values are the
// definitions' own arithmetic (hand-computed below).
#include "ambsynth/study/result_store.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "ambsynth/study/optimization_goal.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::TempDir;

TEST(EvaluationStatus, RoundTripsAndRefusesOthers) {
  for (auto s : {EvaluationStatus::kOk, EvaluationStatus::kFailed})
    EXPECT_EQ(EvaluationStatusFromString(ToString(s)), s);
  EXPECT_FALSE(EvaluationStatusFromString("OK").has_value());
  EXPECT_FALSE(EvaluationStatusFromString("").has_value());
}

TEST(ResultStore, WritesReadsAndReopens) {
  TempDir dir;
  const std::string path = dir.File("store.sqlite");
  {
    ResultStore store(path);
    store.SetMeta("run_id", "r1");
    StoredEvaluation a;
    a.eval_id = 2;
    a.params = R"({"kp":2})";
    a.metrics = R"({"m":1.5})";
    a.status = EvaluationStatus::kOk;
    a.seconds = 0.25;
    a.worker = 1;
    store.Insert("r1", a);
    StoredEvaluation b;
    b.eval_id = 0;
    b.status = EvaluationStatus::kFailed;
    b.message = "bad gap";
    store.Insert("r1", b);
    store.Insert("other", a);  // another run id: not among r1's rows
  }
  const ResultStore ro(path, ResultStore::Access::kReadOnly);
  EXPECT_EQ(ro.Meta("run_id"), "r1");
  EXPECT_EQ(ro.Meta("absent"), "");
  EXPECT_EQ(ro.Completed("r1"), (std::set<int>{0, 2}));
  const auto rows = ro.Rows("r1");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].eval_id, 0);  // sorted by id
  EXPECT_FALSE(rows[0].ok());
  EXPECT_EQ(rows[0].message, "bad gap");
  EXPECT_EQ(rows[1].params, R"({"kp":2})");
  EXPECT_EQ(rows[1].metrics, R"({"m":1.5})");
  EXPECT_TRUE(rows[1].ok());
  EXPECT_EQ(rows[1].seconds, 0.25);
  EXPECT_EQ(rows[1].worker, 1);
  EXPECT_EQ(ro.Rows("").size(), 3u);  // every run id
}

TEST(ResultStore, RefusesWhatIsNotAStore) {
  TempDir dir;
  dir.Write("junk.sqlite", std::string(4096, 'g'));
  EXPECT_THROW(ResultStore(dir.File("junk.sqlite")), std::runtime_error);
  EXPECT_THROW(ResultStore(dir.File("junk.sqlite"), ResultStore::Access::kReadOnly),
               std::runtime_error);
  EXPECT_THROW(ResultStore(dir.File("absent.sqlite"), ResultStore::Access::kReadOnly),
               std::runtime_error);
}

OptimizationGoal VoltageGoal() {
  OptimizationGoal g;
  g.objective = "voltage.peak_max_V";
  MetricBound lo;
  lo.metric = "stability.min_damping_ratio";
  lo.has_min = true;
  lo.min = 0.001;
  MetricBound hi;
  hi.metric = "sensitivity.peak_max";
  hi.has_max = true;
  hi.max = 3.0;
  g.constraints = {lo, hi};
  return g;
}

TEST(OptimizationGoal, ScaledConstraintsAndTolerance) {
  const OptimizationGoal g = VoltageGoal();
  // min 0.001: g = (0.001 - m) / max(1, 0.001) = 0.001 - m.
  EXPECT_DOUBLE_EQ(g.constraints[0].Value({{"stability.min_damping_ratio", 0.0004}}, true), 0.0006);
  // max 3: g = (m - 3) / 3.
  EXPECT_DOUBLE_EQ(g.constraints[1].Value({{"sensitivity.peak_max", 3.6}}, false), 0.2);
  EXPECT_EQ(g.constraints[1].Value({}, false), 1.0);  // missing: violated
  EXPECT_EQ(g.constraints[1].Value({{"sensitivity.peak_max", NAN}}, false), 1.0);
  // Within the tolerance (1e-6 of 3 is 3e-6 in the metric): feasible.
  const MetricMap edge = {{"stability.min_damping_ratio", 0.001},
                          {"sensitivity.peak_max", 3.0 + 2e-6},
                          {"voltage.peak_max_V", 100.0}};
  EXPECT_TRUE(g.Feasible(edge));
  MetricMap over = edge;
  over["sensitivity.peak_max"] = 3.0 + 4e-6;
  const auto v = g.Violations(over);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0], "sensitivity.peak_max = 3 > max 3");
  MetricMap missing = edge;
  missing.erase("stability.min_damping_ratio");
  EXPECT_EQ(g.Violations(missing), std::vector<std::string>{"stability.min_damping_ratio missing"});
  // An extra bound (a Pareto stage's epsilon) on top of the goal's own.
  MetricBound eps;
  eps.metric = "voltage.peak_max_V";
  eps.has_max = true;
  eps.max = 90.0;
  EXPECT_FALSE(g.Feasible(edge, {eps}));
}

TEST(OptimizationGoal, ObjectiveAndWeightedSum) {
  OptimizationGoal g = VoltageGoal();
  EXPECT_EQ(g.Objective({{"voltage.peak_max_V", 111.0}}), 111.0);
  EXPECT_TRUE(std::isnan(g.Objective({})));
  g.maximize = true;
  EXPECT_EQ(g.Minimised({{"voltage.peak_max_V", 111.0}}), -111.0);
  g.objective = "weighted_sum";
  g.terms = {{"a", 2.0, 4.0, {}}, {"b", 1.0, 0.5, {}}};
  EXPECT_DOUBLE_EQ(g.Objective({{"a", 3.0}, {"b", 1.0}}), 2.0 * 3.0 / 4.0 + 1.0 / 0.5);
  EXPECT_TRUE(std::isnan(g.Objective({{"a", 3.0}})));
  EXPECT_EQ(g.ObjectiveName(), "weighted sum");
}

TEST(OptimizationGoal, JsonRoundTrip) {
  OptimizationGoal g = VoltageGoal();
  g.maximize = true;
  g.terms = {{"a", 2.0, 4.0, {}}};
  g.objective = "weighted_sum";
  bool known = false;
  const OptimizationGoal r = OptimizationGoal::FromJson(g.ToJson(), &known);
  EXPECT_TRUE(known);
  EXPECT_EQ(r.ToJson(), g.ToJson());
  EXPECT_EQ(r.constraints.size(), 2u);
  EXPECT_TRUE(r.maximize);
  // An older summary without constraints: the objective is known, feasibility not.
  nlohmann::json old = g.ToJson();
  old.erase("constraints");
  const OptimizationGoal o = OptimizationGoal::FromJson(old, &known);
  EXPECT_FALSE(known);
  EXPECT_EQ(o.objective, "weighted_sum");
  EXPECT_THROW(OptimizationGoal::FromJson(nlohmann::json::array(), &known), std::invalid_argument);
  EXPECT_THROW(OptimizationGoal::FromJson({{"objective", 3}}, &known), std::invalid_argument);
}

}  // namespace
}  // namespace ambsynth
