#include "ambsynth/study/bearing_config.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "ambsynth/study/config_reader.h"

namespace ambsynth {

namespace {

constexpr double kPiLocal = 3.14159265358979323846;

Dimension Temperature() {
  Dimension d;
  d.exp = {0, 0, 0, 0, 1};
  return d;
}

// A temperature: "75 degC" or a quantity in K ("348.15 K", or a bare number in K).
double TemperatureValueUnchecked(const ConfigNode& n, const std::string& key) {
  if (!n.IsScalar()) throw InputError(n.mark(), "expected a temperature", key, n.Describe());
  const std::string& s = n.scalar();
  const std::string suffix = "degC";
  if (s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0) {
    std::string num = s.substr(0, s.size() - suffix.size());
    try {
      size_t used = 0;
      const double c = std::stod(num, &used);
      while (used < num.size() && num[used] == ' ') ++used;
      if (used != num.size()) throw std::invalid_argument("trailing text");
      return c + 273.15;
    } catch (const std::exception&) {
      throw InputError(n.mark(), "malformed temperature (expected e.g. '20 degC' or '293.15 K')",
                       key, s);
    }
  }
  return ScalarQuantity(n, key, Temperature());
}

double TemperatureValue(const ConfigNode& n, const std::string& key) {
  const double t = TemperatureValueUnchecked(n, key);
  // Absolute zero to well above any winding insulation class.
  if (!(t > 0.0 && t < 2000.0))
    throw InputError(n.mark(),
                     "temperature outside 0 to 2000 K (-273.15 to 1726.85 degC)", key, n.scalar());
  return t;
}

// Maps a magnetics-layer check ("field: why") to an InputError at that key in
// the first of `maps` that has it (or at the first map itself).

const Dimension& PerMeter2Current() {
  static const Dimension d = dim::Current() / dim::Area();
  return d;
}

int RawNode(const ConfigNode& n, const std::string& key) {
  const int v = ScalarInt(n, key);
  if (v < 1) throw InputError(n.mark(), "node numbers start at 1", key, n.scalar());
  return v - 1;
}

SensorSpec ParseSensor(const ConfigNode& node, const std::string& what, const NodeResolver& nodes,
                       double default_angle, bool allow_location) {
  MapReader r(node, what);
  SensorSpec s;
  s.gain = r.Positive("gain", dim::Voltage() / dim::Length());
  s.bandwidth_hz = r.NonNegative("bandwidth", dim::Frequency(), 0.0) / (2.0 * kPiLocal);
  s.angle = default_angle;
  if (allow_location) {
    auto resolve = [&](const ConfigNode& v, const std::string& key) {
      return nodes ? nodes(v, key) : RawNode(v, key);
    };
    if (const ConfigNode* n = r.Node("node")) s.node = resolve(*n, "node");
    if (const ConfigNode* n = r.Node("reference_node")) {
      s.reference_node =
          n->IsScalar() && n->scalar() == "ground" ? -2 : resolve(*n, "reference_node");
    }
    s.angle = r.Quantity("angle", dim::None(), default_angle);
  }
  r.Finish();
  return s;
}

}  // namespace

ActuatorSpec ParseActuator(const ConfigNode& node) {
  MapReader r(node, "actuator");
  ActuatorSpec a;
  a.turns = r.Int("turns");
  a.gap = r.Quantity("gap", dim::Length());
  a.pole_area = r.Quantity("pole_area", dim::Area());
  a.pole_angle = r.Quantity("pole_angle", dim::None());
  a.bias_current = r.Quantity("bias_current", dim::Current());
  a.iron_path_length = r.NonNegative("iron_path_length", dim::Length(), 0.0);
  a.iron_relative_permeability = r.Quantity("iron_relative_permeability", dim::None(), 0.0);
  a.saturation_flux_density = r.Quantity("saturation_flux_density", dim::FluxDensity(), 0.0);
  a.max_current = r.Quantity("max_current", dim::Current(), 0.0);
  a.max_control_current = r.Quantity("max_control_current", dim::Current(), 0.0);
  a.current_density_limit = r.Quantity("current_density_limit", PerMeter2Current(), 6e6);
  a.static_load = r.Quantity("static_load", dim::Force(), 0.0);
  a.axes = r.Int("axes", 2);
  a.eddy_current_corner = r.Quantity("eddy_current_corner", dim::Frequency(), 0.0);
  if (!(a.eddy_current_corner >= 0) || !std::isfinite(a.eddy_current_corner))
    r.Fail("eddy_current_corner", "must be positive (or 0 for no eddy-current lag)");
  const ConfigNode& wn = RequireMap(r.RequiredNode("winding"), "winding");
  MapReader w(wn, "actuator.winding");
  a.winding.resistance = w.OptionalQuantity("resistance", dim::Resistance());
  a.winding.wire_diameter = w.Quantity("wire_diameter", dim::Length(), 0.0);
  a.winding.wire_gauge = w.Has("wire_gauge") ? w.Int("wire_gauge") : -1;
  if (a.winding.wire_gauge == -1 && w.Has("wire_gauge"))
    w.Fail("wire_gauge", "unknown wire gauge (AWG 0 to 40 are known)");
  a.winding.mean_turn_length = w.Quantity("mean_turn_length", dim::Length(), 0.0);
  if (const ConfigNode* t = w.Node("temperature"))
    a.winding.temperature = TemperatureValue(*t, "temperature");
  a.winding.fill_factor = w.Quantity("fill_factor", dim::None(), 0.0);
  w.Finish();
  r.Finish();
  try {
    Actuator check(a);
  } catch (const std::invalid_argument& e) {
    ThrowAtField(e, node, "actuator");
  }
  return a;
}

AmplifierSpec ParseAmplifier(const ConfigNode& node, const Actuator& coil) {
  MapReader r(node, "amplifier");
  AmplifierSpec a;
  a.gain = r.Quantity("gain", dim::Current() / dim::Voltage());
  a.bandwidth_hz = r.Quantity("bandwidth", dim::Frequency(), 0.0) / (2.0 * kPiLocal);
  a.loop_gain = r.Quantity("loop_gain", dim::Resistance(), 0.0);
  a.max_voltage = r.Quantity("max_voltage", dim::Voltage(), 0.0);
  a.max_current = r.Quantity("max_current", dim::Current(), 0.0);
  a.delay = r.Quantity("delay", dim::Time(), 0.0);
  if (!(a.delay >= 0) || !std::isfinite(a.delay))
    r.Fail("delay", "the amplifier delay must be >= 0");
  a.delay_order = r.Int("delay_order", 4);
  if (a.delay_order < 1 || a.delay_order > 8) r.Fail("delay_order", "must be 1 to 8");
  r.Finish();
  if (a.bandwidth_hz < 0) r.Fail("bandwidth", "must be positive");
  if (a.loop_gain < 0) r.Fail("loop_gain", "must be positive");
  try {
    Amplifier check(a, coil.Resistance(), coil.Inductance());
  } catch (const std::invalid_argument& e) {
    ThrowAtField(e, node, "amplifier");
  }
  return a;
}

BearingSpec ParseBearing(const ConfigNode& node, const NodeResolver& nodes, bool require_nodes) {
  MapReader r(node, "bearing");
  BearingSpec b;
  auto resolve = [&](const ConfigNode& v, const std::string& key) {
    return nodes ? nodes(v, key) : RawNode(v, key);
  };
  b.name = require_nodes ? r.String("name") : r.String("name", "bearing");
  if (b.name.empty() || b.name.find_first_of(" /\\") != std::string::npos)
    r.Fail("name", "must be a non-empty name without spaces or slashes");
  if (require_nodes) {
    b.rotor_node = resolve(r.RequiredNode("rotor_node"), "rotor_node");
  } else if (const ConfigNode* n = r.Node("rotor_node")) {
    b.rotor_node = resolve(*n, "rotor_node");
  }
  if (const ConfigNode* n = r.Node("stator_node")) {
    if (!(n->IsScalar() && n->scalar() == "ground")) {
      b.stator_node = resolve(*n, "stator_node");
      if (b.stator_node == b.rotor_node) r.Fail("stator_node", "must differ from rotor_node");
    }
  }
  b.frame_angle = r.Quantity("frame_angle", dim::None(), 0.0);
  b.actuator = ParseActuator(r.RequiredNode("actuator"));
  const Actuator act(b.actuator);
  b.amplifier = ParseAmplifier(r.RequiredNode("amplifier"), act);
  const bool common = r.Has("sensor");
  if (common && (r.Has("sensor_x") || r.Has("sensor_y")))
    r.Fail("sensor", "give 'sensor' (both axes) or 'sensor_x' and 'sensor_y', not both");
  if (common) {
    const ConfigNode& s = r.RequiredNode("sensor");
    b.sensor_x = ParseSensor(s, "bearing.sensor", nodes, 0.0, false);
    b.sensor_y = b.sensor_x;
    b.sensor_y.angle = 0.5 * kPiLocal;
  } else {
    b.sensor_x = ParseSensor(r.RequiredNode("sensor_x"), "bearing.sensor_x", nodes, 0.0, true);
    b.sensor_y =
        ParseSensor(r.RequiredNode("sensor_y"), "bearing.sensor_y", nodes, 0.5 * kPiLocal, true);
    if (std::abs(std::sin(b.sensor_y.angle - b.sensor_x.angle)) < 1e-3)
      r.Fail("sensor_y",
             "the two sensors measure the same direction (their angles differ by 0 or 180 deg)");
  }
  if (const ConfigNode* n = r.Node("equivalent_pd")) {
    MapReader p(*n, "bearing.equivalent_pd");
    EquivalentPd pd;
    pd.kp = p.Quantity("kp", dim::None());
    pd.kd = p.Quantity("kd", dim::Time(), 0.0);
    p.Finish();
    if (pd.kd < 0) p.Fail("kd", "must not be negative");
    b.equivalent_pd = pd;
  }
  if (r.Has("catcher_clearance")) {
    b.catcher_clearance = r.Quantity("catcher_clearance", dim::Length());
    if (!(b.catcher_clearance > 0)) r.Fail("catcher_clearance", "must be positive");
  }
  r.Finish();
  return b;
}

ActuatorFile LoadActuatorFile(const std::string& path, const std::vector<std::string>& overrides) {
  ConfigNode root = LoadConfigFile(path);
  for (const auto& o : overrides) ApplyOverride(&root, o);
  if (!root.IsMap())
    throw InputError(root.mark().line ? root.mark() : SourceMark{path, 1, 1},
                     "expected a bearing or actuator mapping", "", root.Describe());
  ActuatorFile out;
  if (root.Find("actuator")) {
    out.bearing = ParseBearing(root, nullptr, false);
    out.actuator = out.bearing->actuator;
  } else {
    out.actuator = ParseActuator(root);
  }
  return out;
}

}  // namespace ambsynth
