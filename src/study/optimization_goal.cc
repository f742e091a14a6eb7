#include "ambsynth/study/optimization_goal.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ambsynth {

MetricMap MetricsFromJson(const nlohmann::json& metrics) {
  MetricMap m;
  if (!metrics.is_object()) return m;
  for (const auto& [k, v] : metrics.items())
    if (v.is_number()) m[k] = v.get<double>();
  return m;
}

namespace {

// The metric's value, NaN when missing or not finite.
double Get(const MetricMap& m, const std::string& name) {
  const auto it = m.find(name);
  return it == m.end() || !std::isfinite(it->second) ? std::nan("") : it->second;
}

}  // namespace

double MetricBound::Value(const MetricMap& m, bool lower) const {
  const double v = Get(m, metric);
  if (!std::isfinite(v)) return 1.0;  // missing: violated
  if (lower) return (min - v) / std::max(1.0, std::abs(min));
  return (v - max) / std::max(1.0, std::abs(max));
}

double OptimizationGoal::Objective(const MetricMap& m) const {
  if (terms.empty()) return Get(m, objective);
  double f = 0.0;
  for (const auto& t : terms) {
    const double v = Get(m, t.metric);
    if (!std::isfinite(v)) return std::nan("");
    f += t.weight * v / t.scale;
  }
  return f;
}

std::string OptimizationGoal::ObjectiveName() const {
  return terms.empty() ? objective : std::string("weighted sum");
}

std::vector<std::string> OptimizationGoal::Violations(const MetricMap& m,
                                                      const std::vector<MetricBound>& extra) const {
  std::vector<std::string> out;
  const auto check = [&](const MetricBound& b) {
    const double v = Get(m, b.metric);
    if (!std::isfinite(v)) {
      out.push_back(fmt::format("{} missing", b.metric));
      return;
    }
    if (b.has_min && b.Value(m, true) > kConstraintTolerance)
      out.push_back(fmt::format("{} = {:.6g} < min {:.6g}", b.metric, v, b.min));
    if (b.has_max && b.Value(m, false) > kConstraintTolerance)
      out.push_back(fmt::format("{} = {:.6g} > max {:.6g}", b.metric, v, b.max));
  };
  for (const auto& b : constraints) check(b);
  for (const auto& b : extra) check(b);
  return out;
}

bool OptimizationGoal::Feasible(const MetricMap& m, const std::vector<MetricBound>& extra) const {
  return Violations(m, extra).empty();
}

nlohmann::json OptimizationGoal::ToJson() const {
  nlohmann::json j = {{"objective", objective}, {"direction", maximize ? "maximize" : "minimize"}};
  nlohmann::json cons = nlohmann::json::array();
  for (const auto& b : constraints) {
    nlohmann::json c = {{"metric", b.metric}};
    if (b.has_min) c["min"] = b.min;
    if (b.has_max) c["max"] = b.max;
    cons.push_back(c);
  }
  j["constraints"] = cons;
  if (!terms.empty()) {
    nlohmann::json ts = nlohmann::json::array();
    for (const auto& t : terms)
      ts.push_back({{"metric", t.metric}, {"weight", t.weight}, {"scale", t.scale}});
    j["terms"] = ts;
  }
  return j;
}

OptimizationGoal OptimizationGoal::FromJson(const nlohmann::json& o, bool* constraints_known) {
  if (!o.is_object()) throw std::invalid_argument("optimize: not a JSON object");
  const auto text = [](const nlohmann::json& j, const char* key) {
    if (!j.contains(key) || !j[key].is_string())
      throw std::invalid_argument(fmt::format("optimize: '{}' missing or not text", key));
    return j[key].get<std::string>();
  };
  const auto number = [](const nlohmann::json& j, const char* key) {
    if (!j.contains(key) || !j[key].is_number())
      throw std::invalid_argument(fmt::format("optimize: '{}' missing or not a number", key));
    return j[key].get<double>();
  };
  OptimizationGoal g;
  g.objective = text(o, "objective");
  const std::string direction = o.contains("direction") ? text(o, "direction") : "minimize";
  if (direction != "minimize" && direction != "maximize")
    throw std::invalid_argument(fmt::format("optimize: direction '{}'", direction));
  g.maximize = direction == "maximize";
  if (o.contains("terms")) {
    if (!o["terms"].is_array()) throw std::invalid_argument("optimize: 'terms' not a list");
    for (const auto& t : o["terms"])
      g.terms.push_back({text(t, "metric"), number(t, "weight"), number(t, "scale"), {}});
  }
  *constraints_known = o.contains("constraints");
  if (*constraints_known) {
    if (!o["constraints"].is_array())
      throw std::invalid_argument("optimize: 'constraints' not a list");
    for (const auto& c : o["constraints"]) {
      MetricBound b;
      b.metric = text(c, "metric");
      b.has_min = c.contains("min");
      b.has_max = c.contains("max");
      if (b.has_min) b.min = number(c, "min");
      if (b.has_max) b.max = number(c, "max");
      g.constraints.push_back(b);
    }
  }
  return g;
}

}  // namespace ambsynth
