#include "ambsynth/study/disturbance_config.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <set>

#include "ambsynth/study/config_reader.h"

namespace ambsynth {

namespace {

// Body index of each global node, from the spec (same numbering as RotorModel).
std::vector<int> NodeBodies(const RotorModelSpec& m) {
  std::vector<int> out;
  for (size_t b = 0; b < m.bodies.size(); ++b)
    for (int i = 0; i < m.bodies[b].NodeCount(); ++i) out.push_back(static_cast<int>(b));
  return out;
}

int SpinningNode(const ConfigNode& v, const std::string& key, const RotorModelSpec& m,
                 const std::vector<int>& bodies) {
  const int n = ScalarInt(v, key);
  if (n < 1 || n > static_cast<int>(bodies.size()))
    throw InputError(
        v.mark(), fmt::format("node number out of range (the model has nodes 1-{})", bodies.size()),
        key, v.scalar());
  const BodySpec& body = m.bodies[bodies[n - 1]];
  if (!body.spinning)
    throw InputError(
        v.mark(),
        fmt::format("imbalance on node {} of the non-rotating body '{}' (imbalance needs a "
                    "spinning body)",
                    n, body.name),
        key, v.scalar());
  return n - 1;
}

}  // namespace

DisturbanceSpec ParseDisturbances(const ConfigNode& node, const RotorModelSpec& model,
                                  const std::vector<BearingSpec>& bearings) {
  DisturbanceSpec d;
  const std::vector<int> bodies = NodeBodies(model);
  MapReader r(node, "disturbances");
  if (const ConfigNode* n = r.Node("imbalance")) {
    for (const auto& item : RequireSeq(*n, "imbalance").items()) {
      MapReader ir(item, "imbalance");
      ImbalanceSpec s;
      s.node = SpinningNode(ir.RequiredNode("node"), "node", model, bodies);
      if (ir.Has("amount") == (ir.Has("mass") || ir.Has("eccentricity")))
        throw InputError(item.mark(),
                         "imbalance: give 'amount' (kg m) or 'mass' and 'eccentricity'", "amount");
      if (ir.Has("amount")) {
        s.amount = ir.Quantity("amount", dim::MassLength());
        if (s.amount < 0) ir.Fail("amount", "must not be negative");
      } else {
        const double mass = ir.Positive("mass", dim::Mass());
        const double e = ir.Quantity("eccentricity", dim::Length());
        if (e < 0) ir.Fail("eccentricity", "must not be negative");
        s.amount = mass * e;
      }
      s.phase = ir.Quantity("phase", dim::None(), 0.0);
      ir.Finish();
      d.imbalance.push_back(s);
    }
  }
  if (const ConfigNode* n = r.Node("iso1940")) {
    MapReader ir(*n, "disturbances.iso1940");
    const double grade = ir.Positive("grade", dim::Length() / dim::Time());
    const double mass = ir.Positive("rotor_mass", dim::Mass());
    const double wmax = ir.Positive("max_speed", dim::Frequency());
    std::vector<int> planes;
    for (const auto& v : RequireSeq(ir.RequiredNode("planes"), "planes").items())
      planes.push_back(SpinningNode(v, "planes", model, bodies));
    if (planes.empty()) ir.Fail("planes", "list at least one plane (node)");
    std::vector<double> phases(planes.size(), 0.0);
    if (const ConfigNode* p = ir.Node("phases")) {
      const auto& items = RequireSeq(*p, "phases").items();
      if (items.size() != planes.size()) ir.Fail("phases", "give one phase per plane");
      for (size_t i = 0; i < items.size(); ++i)
        phases[i] = ScalarQuantity(items[i], "phases", dim::None());
    }
    ir.Finish();
    const double per_plane = mass * grade / wmax / static_cast<double>(planes.size());
    for (size_t i = 0; i < planes.size(); ++i)
      d.imbalance.push_back({planes[i], per_plane, phases[i]});
  }
  if (const ConfigNode* n = r.Node("runout")) {
    std::vector<std::string> names;
    for (const auto& b : bearings) names.push_back(b.name);
    std::set<int> seen;
    for (const auto& item : RequireSeq(*n, "runout").items()) {
      MapReader rr(item, "runout");
      std::vector<int> which;
      for (const auto& v : RequireSeq(rr.RequiredNode("bearings"), "bearings").items()) {
        const std::string s = ScalarString(v, "bearings");
        auto it = std::find(names.begin(), names.end(), s);
        if (it == names.end()) {
          const std::string hint = ClosestMatch(s, names);
          throw InputError(
              v.mark(),
              fmt::format("runout: no bearing of that name{}",
                          hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint)),
              "bearings", s);
        }
        const int b = static_cast<int>(it - names.begin());
        if (!seen.insert(b).second)
          throw InputError(v.mark(), "runout: this bearing already has a runout table", "bearings",
                           s);
        which.push_back(b);
      }
      std::vector<RunoutHarmonic> hs;
      std::set<int> orders;
      for (const auto& h : RequireSeq(rr.RequiredNode("harmonics"), "harmonics").items()) {
        MapReader hr(h, "runout harmonic");
        RunoutHarmonic rh;
        const ConfigNode& on = hr.RequiredNode("order");
        rh.order = ScalarInt(on, "order");
        if (rh.order <= 0)
          throw InputError(on.mark(), "runout: a harmonic order must be a positive integer",
                           "order", on.scalar());
        if (!orders.insert(rh.order).second)
          throw InputError(on.mark(), "runout: harmonic order given twice", "order", on.scalar());
        rh.amplitude = hr.Quantity("amplitude", dim::Length());
        if (rh.amplitude < 0) hr.Fail("amplitude", "must not be negative");
        rh.phase = hr.Quantity("phase", dim::None(), 0.0);
        hr.Finish();
        hs.push_back(rh);
      }
      rr.Finish();
      for (int b : which) d.runout.push_back({b, hs});
    }
  }
  r.Finish();
  return d;
}

}  // namespace ambsynth
