#include "ambsynth/study/controller_config.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>

#include "ambsynth/control/pole_placement.h"
#include "ambsynth/magnetics/actuator.h"
#include "ambsynth/study/config_reader.h"

namespace ambsynth {

namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

ControllerSpec ParseChain(MapReader& r) {
  ControllerSpec c;
  c.kp = r.Quantity("kp", dim::None(), 0.0);
  c.kd = r.Quantity("kd", dim::Time(), 0.0);
  if (r.Has("cutoff") && (r.Has("tau_p") || r.Has("tau_d")))
    r.Fail("cutoff", "give 'cutoff' or the time constants tau_p/tau_d, not both");
  if (const ConfigNode* n = r.Node("cutoff")) {
    const double fc = ScalarQuantity(*n, "cutoff", dim::Frequency());
    if (!(fc > 0))
      throw InputError(n->mark(), "controller: cutoff must be positive", "cutoff", n->scalar());
    c.tau_p = c.tau_d = 1.0 / fc;  // fc is angular: tau = 1 / (2 pi f)
  }
  c.tau_p = r.Quantity("tau_p", dim::Time(), c.tau_p);
  c.tau_d = r.Quantity("tau_d", dim::Time(), c.tau_d);
  c.kint = r.Quantity("kint", dim::None(), 0.0);
  c.tau_int = r.Quantity("tau_int", dim::Time(), 0.0);
  if (c.kint != 0 && !r.Has("tau_int"))
    r.Fail("kint", "an integrator needs tau_int (Kint / (tau_int s + 1))");
  if (const ConfigNode* n = r.Node("leads")) {
    for (const auto& item : RequireSeq(*n, "leads").items()) {
      MapReader lr(item, "lead");
      LeadSpec l;
      if (lr.Has("centre")) {
        l.centre = lr.Quantity("centre", dim::Frequency());
        l.gain = lr.Quantity("gain", dim::None());
        if (!(l.centre > 0)) lr.Fail("centre", "must be positive");
        if (lr.Choice("gain_as", {"ratio", "dB"}, "ratio") == "dB") {
          // A unit-DC-gain lead needs a high/low gain ratio above 1, i.e. a positive dB value.
          if (!(l.gain > 0))
            lr.Fail("gain",
                    "with gain_as: dB the gain (20 log10 of the high/low gain ratio) "
                    "must be positive");
          l.gain_as = LeadGainAs::kDecibel;
          l.gain = std::pow(10.0, l.gain / 20.0);
        }
      } else {
        if (lr.Has("gain_as"))
          lr.Fail("gain_as", "applies to leads given by 'centre' and 'gain' only");
        l.z0 = lr.Quantity("zero", dim::Frequency());
        l.p0 = lr.Quantity("pole", dim::Frequency());
        l.kld = lr.Quantity("gain", dim::None());
        if (l.p0 >= 0)
          lr.Fail("pole", "the lead's pole must lie in the left half-plane (negative)");
        if (l.z0 >= 0)
          lr.Fail("zero", "the lead's zero must lie in the left half-plane (negative)");
      }
      lr.Finish();
      c.leads.push_back(l);
    }
  }
  if (const ConfigNode* n = r.Node("notches")) {
    for (const auto& item : RequireSeq(*n, "notches").items()) {
      MapReader nr(item, "notch");
      NotchSpec ns;
      if (nr.Has("harmonic") == nr.Has("centre"))
        throw InputError(item.mark(), "notch: give 'harmonic' (tracking) or 'centre' (fixed)",
                         "harmonic");
      ns.tracking = nr.Has("harmonic");
      if (ns.tracking) {
        ns.harmonic = nr.Quantity("harmonic", dim::None());
        if (!(ns.harmonic > 0)) nr.Fail("harmonic", "must be positive");
      } else {
        ns.centre = nr.Quantity("centre", dim::Frequency());
        if (!(ns.centre > 0)) nr.Fail("centre", "must be positive");
      }
      ns.name = nr.String("name", ns.tracking ? fmt::format("{}X", ns.harmonic)
                                              : fmt::format("{:.0f}rad/s", ns.centre));
      ns.q = nr.Quantity("q", dim::None(), 10.0);
      if (!(ns.q > 0)) nr.Fail("q", "must be positive");
      ns.on_from = nr.NonNegative("on_from", dim::Frequency(), 0.0);
      ns.on_to = nr.Quantity("on_to", dim::Frequency(), 0.0);
      if (nr.Has("on_to") && !(ns.on_to > ns.on_from)) nr.Fail("on_to", "must be above on_from");
      nr.Finish();
      // A notch is addressed by its name (--set and sweep paths such as
      // controllers.NAME.notches.1X.q, the report's filter table): two of one
      // name would make that address ambiguous.
      for (const auto& other : c.notches)
        if (other.name == ns.name)
          throw InputError(
              nr.Has("name") ? item.Find("name")->mark() : item.mark(),
              nr.Has("name")
                  ? "notch: a second notch of this name in one controller (names must be unique)"
                  : "notch: a second notch with the default name of an earlier one (give each a "
                    "distinct 'name')",
              "name", ns.name);
      c.notches.push_back(ns);
    }
  }
  if (const ConfigNode* n = r.Node("lowpass")) {
    MapReader lr(*n, "lowpass");
    c.lowpass = lr.Quantity("frequency", dim::Frequency());
    c.lowpass_order = lr.Int("order", 1);
    if (!(c.lowpass > 0)) lr.Fail("frequency", "must be positive");
    if (c.lowpass_order < 1 || c.lowpass_order > 2) lr.Fail("order", "must be 1 or 2");
    lr.Finish();
  }
  if (const ConfigNode* n = r.Node("digital")) {
    MapReader dr(*n, "digital");
    const double fs = dr.Quantity("sample_rate", dim::Frequency());
    if (!(fs > 0))
      dr.Fail("sample_rate", "must be positive (omit 'digital' for an analog controller)");
    c.digital.sample_rate_hz = fs / kTwoPi;  // dim::Frequency() is angular
    c.digital.computation_delay = dr.Quantity("computation_delay", dim::Time(), 0.0);
    c.digital.prewarp = dr.Bool("prewarp", true);
    if (const ConfigNode* a = dr.Node("anti_alias")) {
      MapReader ar(*a, "digital.anti_alias");
      const double fa = ar.Quantity("frequency", dim::Frequency());
      if (!(fa > 0)) ar.Fail("frequency", "must be positive");
      c.digital.anti_alias_hz = fa / kTwoPi;
      c.digital.anti_alias_order = ar.Int("order", 2);
      if (c.digital.anti_alias_order < 1 || c.digital.anti_alias_order > 2)
        ar.Fail("order", "must be 1 or 2");
      ar.Finish();
    }
    dr.Finish();
  }
  if (const ConfigNode* n = r.Node("delay")) {
    MapReader dr(*n, "delay");
    c.delay = dr.Quantity("time", dim::Time());
    c.delay_order = dr.Int("order", 2);
    if (!(c.delay > 0)) dr.Fail("time", "must be positive");
    if (c.delay_order < 1 || c.delay_order > 8) dr.Fail("order", "must be 1 to 8");
    dr.Finish();
  }
  return c;
}

// `pole_placement` (control/pole_placement.h): the PID gains of each axis
// from its bearing (Ki, Ks, amplifier, sensor) and the requested poles.
struct PolePlacementRequest {
  const ConfigNode* node = nullptr;
  double mass = 0.0;
  DesiredCubic cubic;
  double w0 = 0.0;
  bool current_loop = true;
  std::optional<double> tau_int;
};

PolePlacementRequest ParsePolePlacement(const ConfigNode& n) {
  MapReader r(n, "pole_placement");
  PolePlacementRequest q;
  q.node = &n;
  q.mass = r.Quantity("mass", dim::Mass());
  if (!(q.mass > 0)) r.Fail("mass", "the mass the axis carries must be positive");
  q.w0 = r.Quantity("natural_frequency", dim::Frequency());
  const double zeta = r.Quantity("damping", dim::None());
  const double alpha = r.Quantity("alpha", dim::None(), 1.0);
  if (!(q.w0 > 0)) r.Fail("natural_frequency", "must be positive");
  if (!(zeta > 0))
    r.Fail("damping",
           "the requested damping ratio must be positive (a pole in the left half-plane)");
  if (!(alpha > 0))
    r.Fail("alpha", "must be positive (the real pole -alpha w0 in the left half-plane)");
  q.cubic = DesiredCubic::FromSeedForm(q.w0, zeta, alpha);
  q.current_loop = r.Choice("current", {"amplifier", "ideal"}, "amplifier") == "amplifier";
  r.Finish();
  return q;
}

void PlaceAxis(const PolePlacementRequest& q, const BearingSpec& bs, int axis, ControllerSpec* c) {
  const Actuator act(bs.actuator);
  const Amplifier amp(bs.amplifier, act.Resistance(), act.Inductance());
  RigidAxisPlant p;
  p.mass = q.mass;
  p.ki = act.Ki();
  p.ks = act.Ks();
  p.amplifier_gain = amp.gain();
  p.current_corner = q.current_loop ? amp.CornerRadPerSec() : 0.0;
  p.sensor_gain = (axis == 0 ? bs.sensor_x : bs.sensor_y).gain;
  PidPlacement g;
  try {
    g = PlacePidPoles(p, q.cubic);
  } catch (const std::invalid_argument& e) {
    // The requested frequency is what the plant cannot follow (or the pole
    // placement as a whole when the bearing is not physical).
    const ConfigNode* f = q.node->Find("natural_frequency");
    throw InputError(f ? f->mark() : q.node->mark(),
                     fmt::format("controller: {} (bearing '{}' axis {})", e.what(), bs.name,
                                 axis == 0 ? "x" : "y"),
                     f ? "natural_frequency" : "pole_placement", f ? f->scalar() : "{...}");
  }
  c->kp = g.kp;
  c->kd = g.kd;
  // Kint / (tau_int s + 1) acts as KI / s above 1 / tau_int: by default that
  // corner is 1000 times below the requested natural frequency.
  if (c->tau_int <= 0) c->tau_int = 1000.0 / q.w0;
  c->kint = g.ki * c->tau_int;
}

}  // namespace

std::vector<ControllerSpec> ParseControllers(const ConfigNode& node,
                                             const std::vector<BearingSpec>& bearings) {
  const ConfigNode& list = RequireSeq(node, "controllers");
  const size_t naxes = 2 * bearings.size();
  std::vector<std::optional<ControllerSpec>> out(naxes);
  std::vector<std::string> names;
  for (const auto& b : bearings) names.push_back(b.name);
  for (const auto& item : list.items()) {
    MapReader r(item, "controller");
    std::vector<int> which;
    if (const ConfigNode* bn = r.Node("bearings")) {
      for (const auto& v : RequireSeq(*bn, "bearings").items()) {
        const std::string s = ScalarString(v, "bearings");
        auto it = std::find(names.begin(), names.end(), s);
        if (it == names.end()) {
          const std::string hint = ClosestMatch(s, names);
          throw InputError(
              v.mark(),
              fmt::format("controller: no bearing of that name (the model's bearings: {}){}",
                          names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", ")),
                          hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint)),
              "bearings", s);
        }
        which.push_back(static_cast<int>(it - names.begin()));
      }
    } else {
      if (bearings.empty())
        throw InputError(item.mark(), "controller: the model has no bearings to control",
                         "bearings");
      for (size_t i = 0; i < bearings.size(); ++i) which.push_back(static_cast<int>(i));
    }
    std::vector<std::pair<int, const ConfigNode*>> axes;
    if (const ConfigNode* an = r.Node("axes")) {
      for (const auto& v : RequireSeq(*an, "axes").items()) {
        const std::string s = ScalarString(v, "axes");
        if (s != "x" && s != "y")
          throw InputError(v.mark(), "controller: an axis is x or y", "axes", s);
        axes.emplace_back(s == "x" ? 0 : 1, &v);
      }
    } else {
      axes = {{0, &item}, {1, &item}};
    }
    std::optional<PolePlacementRequest> request;
    if (const ConfigNode* pn = r.Node("pole_placement")) request = ParsePolePlacement(*pn);
    ControllerSpec c = ParseChain(r);
    r.Finish();
    if (!request) {
      try {
        CheckController(c);
      } catch (const std::invalid_argument& e) {
        ThrowAtField(e, item, "controller");
      }
    }
    for (int b : which)
      for (const auto& [a, mark] : axes) {
        auto& slot = out[2 * b + a];
        if (slot)
          throw InputError(mark->mark(),
                           fmt::format("controller: bearing '{}' axis {} already has a controller",
                                       bearings[b].name, a == 0 ? "x" : "y"),
                           "axes", a == 0 ? "x" : "y");
        ControllerSpec axis = c;
        if (request) {
          PlaceAxis(*request, bearings[b], a, &axis);
          try {
            CheckController(axis);
          } catch (const std::invalid_argument& e) {
            ThrowAtField(e, item, "controller");
          }
        }
        slot = axis;
      }
    if (request)
      for (const char* k : {"kp", "kd", "kint"})
        if (r.Has(k))
          r.Fail(k, "the gains come from 'pole_placement': give one or the other, not both");
  }
  std::vector<ControllerSpec> result;
  for (size_t j = 0; j < naxes; ++j) {
    if (!out[j])
      throw InputError(list.mark(),
                       fmt::format("controllers: bearing '{}' axis {} has no controller",
                                   bearings[j / 2].name, j % 2 == 0 ? "x" : "y"),
                       "controllers");
    result.push_back(*out[j]);
  }
  return result;
}

}  // namespace ambsynth
