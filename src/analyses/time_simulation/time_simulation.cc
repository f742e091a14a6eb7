// Time simulation of the closed loop as an analysis module
// (study/analysis_module.h):
//
//   analyses:
//     time_simulation:
//       speed: 20000 rpm          # constant spin speed (default 0), or a profile:
//         # {from: 0 rpm, to: 12000 rpm, rate: 1000 rpm/s, start: 0 s, step: 60 rpm}
//         # {time: [0 s, 2 s, 3 s], speed: [0 rpm, 6000 rpm, 6000 rpm], step: 30 rpm}
//       duration: 50 ms           # required
//       output_step: 0.05 ms      # sampling of timeseries.csv (default duration / 1000)
//       tolerances: {relative: 1e-6, displacement: 1e-10 m, states: 1e-9}
//       integrator: {max_order: 5}  # BDF order limit (2: A-stable; see below)
//       inputs:                   # time functions on named inputs
//         - {signal: force.n81.x, step: 100 N, at: 5 ms}
//         - {signal: force.n81.y, ramp: {to: 50 N, start: 0 s, end: 10 ms}}
//         - {signal: runout.brg_left.x, sine: {amplitude: 2 um, frequency: 300 Hz,
//                                              phase: 0 deg, start: 0 s}}
//         - {signal: inject.brg_left.x, table: {time: [0 s, 1 ms], value: [0 V, 1 V]}}
//         - {signal: acceleration.x, step: 0.8 gn, at: 5 ms}
//       imbalance: true           # the study's disturbances.imbalance at `speed`
//       runout: true              # the study's disturbances.runout at `speed`
//       saturation: {voltage: true, current: true}  # at max_voltage, max_current
//       actuator: nonlinear  # the magnets' force law and flux linkage (default: linear)
//       digital: sampled          # digital controllers sampled in time (default: delay_model)
//       catcher: {stiffness: 1e8 N/m, damping: 500 N*s/m, friction: 0.1,
//                 journal_radius: 25 mm, surface: outer, clearance: 254 um}
//       outputs: [disp.brg_left.x, voltage.brg_left.x, node40.x]
//       settling_band: 5 %        # of each bearing displacement's peak
//       initial: {mode: 171 Hz, amplitude: 1 um}  # start in a mode: a free decay
//
// The model. The closed loop of the analysed model at the study's speed: the
// structure reduced on the closed-loop modal basis (the retained modes of
// numerics.modes, analysis/closed_loop_modal.h ReducedMatrix: the same model
// the stability verdict is taken from), the coils with their current loops,
// the sensors and the controllers. A digital controller enters by default
// as its continuous delay model (the analog prototype with a Pade
// approximant of the sample-and-hold and computation delay); with `digital:
// sampled` it is sampled in time: the kOpen plant integrated between
// samples, the discrete (Tustin) controllers stepped at every sample and
// their commands held from the sample plus the computation and amplifier
// delays (see "Sampled controllers" below). States start at zero: the rotor levitated and centred
// at the bias point, every state a deviation from it; the study's gravity is not applied (the
// static sag of the linear loop superposes on the response).
//
// Speed profiles. A run-up or coast-down (a rate from `from` to `to`, held at
// `from` until `start`) or a table (linear between its points, held after
// the last). The loop's matrices are computed at a grid of speeds over the
// profile's range (`step`, default 1/200 of the range) and taken linearly
// between them: exact for the gyroscopic and circulatory terms (affine in
// the speed), O(step^2) for tracking notches. The structural basis, so the
// structural states, is the same at every speed. A notch that switches on or
// off inside the range (on_from, on_to, a tracking notch's
// min_tracking_frequency) changes the controller's states: the run is
// integrated in segments of one schedule, split at the instants the speed
// crosses a switch speed (exactly, from the profile), each with its own
// matrices. At a switch the state is carried over: structural, coil, sensor
// and delay states as they are; each controller block present on both sides
// keeps its states; a notch switched on starts at its equilibrium for the
// signal it then receives held constant (control/controller.h
// TransferControllerStates: its output equals its input for the slowly
// varying part, so a static load is carried without a bump, as a filter
// enabled in steady state); a notch switched off is dropped (the command
// steps by what it was removing, as in a controller that switches its
// filters). summary.json lists the switches (notch_switches). Imbalance
// (U Omega(t)^2) and runout follow the rotor's angle, the integral of the
// speed.
//
// Progress: a run that has taken more than 5 s of wall time logs a line at
// each tenth of its simulated time (simulated time, speed, elapsed and an
// estimate of the rest).
//
// Inputs. Every input of the loop (system/closed_loop.h) can be driven:
// forces at any node (force.n<N>.x|y, N), sensor runout (runout.<b>.<axis>,
// m), a voltage added at the controller input (inject.<b>.<axis>, V), and
// the ground's acceleration (acceleration.x|y, m/s^2; "gn" is standard
// gravity): the inertial load -M a on every mass of the model, as seen in
// the accelerating frame of the ground, where the sensors measure. A step
// holds its value from `at` on; a ramp rises linearly from 0 at `start` to
// `to` at `end` and holds it; a sine is amplitude sin(w (t - start) + phase)
// from `start` on; a table is linear between its points (strictly ascending
// times) and holds its first and last values outside them. Imbalance is the
// study's (forward, U Omega^2 at its nodes) and runout its tables (each
// sensor seeing the track at its angle), with the conventions of
// study/disturbance_config.h, so that their steady state is the harmonic
// response's.
//
// Saturation. With saturation.voltage the amplifier's output (the coil
// voltage v = Kpa (ga u - ic) + Kia z of the current loop) is clipped at the
// amplifier's max_voltage: L ic' = sat(v) - R ic - Kb r'. Entries into and
// exits from saturation are located as roots of |v| - Vmax, so the time in
// saturation is exact to the root-finding tolerance. The current loop's
// integrator is not held while clipped (no anti-windup), as in an amplifier
// without one. With saturation.current the current loop's reference ga u
// is limited to the control current the amplifier's max_current leaves
// above the bias (each coil carries bias +- control), |ga u| <= max_current
// - bias, in both of the loop's equations (its error and its integral);
// entries are located as roots. The limit acts on the controller's command
// before the amplifier's delay (the flagship's 12.5 us): the reference
// inside the loop is that command delayed.
//
// Actuator force. By default the actuators' force is the loop's
// linearisation at the bias point, Ki i + Ks x. With `actuator:
// nonlinear` it is the force law of the two opposed magnets of each axis,
// k (i0 + i)^2 / (ge - x cos a)^2 - k (i0 - i)^2 / (ge + x cos a)^2
// (magnetics/actuator.h Actuator::Force; i the control current, or its
// eddy-current-lagged value where the actuator has an eddy_current_corner,
// x the rotor-minus-stator displacement along the axis), applied as the
// difference from the linearisation, so that small motions are the linear
// loop's. The coils' flux linkage likewise: the control current follows
// dLambda/dt = v - R i with Lambda(x, i) = (lambda(x, i0 + i) -
// lambda(-x, i0 - i)) / 2 of the axis's two coils (lambda = L ge i / (ge -
// x cos a), Actuator::FluxLinkage), so that the inductance the amplifier
// drives grows as the rotor leaves the centre, L ge^2 / (ge^2 - x^2 cos^2 a),
// and the back-EMF follows the currents and the gap; the bias (common-mode)
// current is taken as held by its loop. What stays simple: the coil
// currents' lower limit at zero (i0 +- i is not clamped; saturation.current
// keeps |i| <= max_current - bias), magnetic saturation and eddy currents
// beyond the eddy_current_corner lag. A rotor that closes 90 % of the
// effective gap (a located root) is pulled onto the pole: the run stops at
// the next output sample, with a warning and summary.json pole_contact
// naming the axis and time (the force law is singular at the pole face;
// catcher bearings, where modelled, stop the rotor first).
//
// Sampled controllers (digital: sampled; every controller digital at one
// sample rate). Exactly the sampled-data model of the stability verdict
// (analysis/closed_loop_modal.h Analysed) integrated in time: at t_k = k T
// each axis's controller input e_k is read, its discrete chain steps, and
// the DAC holds u_k from t_k + tau (tau = computation_delay + the
// amplifier's delay) to the next update; every sample and update instant is
// a breakpoint, so the plant's input is piecewise constant and the
// integration restarts at each (the cost: about two restarts per sample,
// 20 kHz on the flagship). Tracking notches over a speed profile are
// re-discretised at each sample; a profile across a notch schedule switch
// is crossed at the first sample after it, the discrete controllers' states
// carried block by block (control/digital.h TransferDiscreteControllerStates:
// a notch switched on starts at its equilibrium). initial.mode is refused. saturation.current
// limits the held command (the current reference ga u_k at max_current - bias) and times it between
// updates.
//
// Catcher bearings. With a `catcher` block every magnetic bearing has a
// backup bearing at its rotor node, acting between rotor and stator node
// (or ground), with the bearing's catcher_clearance (or catcher.clearance)
// as radial clearance. Beyond it, delta = |r| - clearance > 0 (r the rotor-
// minus-stator displacement in the model's x, y): a normal force Fn = max(0,
// k delta + c delta') towards the centre and Coulomb friction mu Fn against
// the slip of the rotor's surface (Omega journal_radius plus the whirl
// velocity; regularised over 1 mm/s), reacting on the stator. `surface:
// inner` is an inside-out rotor whose bore runs on a catcher inside it (the
// contact on the far side, the surface moving the other way there). Touchdowns
// and separations are located as roots of |r| - clearance (never found by
// small steps); each is counted, and the contact's normal force is a column
// of timeseries.csv (contact.<bearing>_N). The spin speed stays constant
// (no drag torque on the rotor's speed).
//
// Integration: CVODE BDF (analysis/time_integration.h) with the reduced
// matrix as Jacobian. Tolerances: `relative` for every state; `displacement`
// is the absolute tolerance in metres of the structure, mapped onto each
// modal state through its largest translation in the basis (so a modal state
// is resolved to that displacement anywhere on the model); `states` the
// absolute tolerance of the coil, sensor and controller states (A, A s, V).
// `integrator.max_order` limits the BDF order (default 5, with CVODE's
// stability-limit detection). BDF2 is A-stable: on a model with many lightly
// damped modes far above the time scale of interest it takes larger steps
// than the higher orders (the flywheel's 0.8 g step: 2.3x faster at order 2),
// while on a small, well-damped model the higher orders need far fewer steps
// at tight tolerances (25x fewer at rtol 1e-8 on the 21-node machine of
// tests/analyses/data/time_steady.yaml).
//
// Outputs: timeseries.csv (time_s, then each output: displacements in um,
// currents in A, voltages in V; 10 significant digits), summary.json
// `time_simulation` (the peaks, the integrator's work, what the model leaves
// out) and the metrics (MetricNames below).
#include "ambsynth/analyses/time_simulation.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>

#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/control/digital.h"
#include "ambsynth/core/files.h"
#include "ambsynth/core/units.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/magnetics/actuator.h"
#include "ambsynth/report/html_report.h"
#include "ambsynth/study/config_reader.h"
#include "ambsynth/study/study_config.h"
#include "ambsynth/system/closed_loop.h"
#include "analyses/registry.h"

namespace ambsynth {

namespace embedded {
extern const char* const kModuleJs_time_simulation_chunks[];
extern const std::size_t kModuleJs_time_simulation_count;
}  // namespace embedded

double TimeFunction::Value(double t) const {
  switch (kind) {
    case Kind::kStep:
      return t >= start ? value : 0.0;
    case Kind::kRamp:
      if (t <= start) return 0.0;
      if (t >= end) return value;
      return value * (t - start) / (end - start);
    case Kind::kSine:
      return t >= start ? value * std::sin(frequency * (t - start) + phase) : 0.0;
    case Kind::kTable: {
      if (t <= times.front()) return values.front();
      if (t >= times.back()) return values.back();
      const size_t k = std::upper_bound(times.begin(), times.end(), t) - times.begin();
      const double w = (t - times[k - 1]) / (times[k] - times[k - 1]);
      return values[k - 1] + w * (values[k] - values[k - 1]);
    }
  }
  return 0.0;
}

std::vector<double> TimeFunction::Breakpoints() const {
  switch (kind) {
    case Kind::kStep:
    case Kind::kSine:
      return {start};
    case Kind::kRamp:
      return {start, end};
    case Kind::kTable:
      return times;
  }
  return {};
}

double SpeedProfile::At(double t) const {
  if (t <= times.front()) return speeds.front();
  if (t >= times.back()) return speeds.back();
  const size_t k = std::upper_bound(times.begin(), times.end(), t) - times.begin();
  const double w = (t - times[k - 1]) / (times[k] - times[k - 1]);
  return speeds[k - 1] + w * (speeds[k] - speeds[k - 1]);
}

double SpeedProfile::Angle(double t) const {
  // Exact for the piecewise-linear speed: trapezoids to the last corner
  // before t, then the part of the segment.
  if (t <= 0) return 0.0;
  double phi = 0.0, t0 = 0.0, w0 = At(0.0);
  for (size_t k = 0; k < times.size(); ++k) {
    if (times[k] <= t0) continue;
    if (times[k] >= t) break;
    phi += 0.5 * (w0 + speeds[k]) * (times[k] - t0);
    t0 = times[k];
    w0 = speeds[k];
  }
  return phi + 0.5 * (w0 + At(t)) * (t - t0);
}

double SpeedProfile::Max() const { return *std::max_element(speeds.begin(), speeds.end()); }
double SpeedProfile::Min() const { return *std::min_element(speeds.begin(), speeds.end()); }

bool TimeSimulationOptions::periodic() const {
  if (imbalance || runout) return true;
  for (const auto& in : inputs)
    if (in.function.periodic()) return true;
  return false;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

bool IsAcceleration(const std::string& s) { return s == "acceleration.x" || s == "acceleration.y"; }

Dimension InputDimension(const std::string& signal) {
  if (IsAcceleration(signal)) return dim::Acceleration();
  if (signal.rfind("force.", 0) == 0) return dim::Force();
  if (signal.rfind("runout.", 0) == 0) return dim::Length();
  return dim::Voltage();  // inject.*
}

// One time function from an input's mapping: exactly one of step (with at),
// ramp, sine and table.
TimeFunction ParseFunction(MapReader& r, const Dimension& d) {
  TimeFunction f;
  int kinds = 0;
  for (const char* k : {"step", "ramp", "sine", "table"}) kinds += r.Has(k) ? 1 : 0;
  if (kinds != 1)
    r.Fail(kinds == 0 ? "signal" : "step",
           "give exactly one of step (with at), ramp, sine and table");
  if (r.Has("step")) {
    f.kind = TimeFunction::Kind::kStep;
    f.value = r.Quantity("step", d);
    f.start = r.NonNegative("at", dim::Time(), 0.0);
  } else if (const ConfigNode* ramp = r.Node("ramp")) {
    MapReader p(*ramp, r.what() + " ramp");
    f.kind = TimeFunction::Kind::kRamp;
    f.value = p.Quantity("to", d);
    f.start = p.NonNegative("start", dim::Time(), 0.0);
    f.end = p.Positive("end", dim::Time());
    if (!(f.end > f.start)) p.Fail("end", "the ramp must end after it starts");
    p.Finish();
  } else if (const ConfigNode* sine = r.Node("sine")) {
    MapReader p(*sine, r.what() + " sine");
    f.kind = TimeFunction::Kind::kSine;
    f.value = p.Quantity("amplitude", d);
    f.frequency = p.Positive("frequency", dim::Frequency());
    f.phase = p.Quantity("phase", dim::None(), 0.0);
    f.start = p.NonNegative("start", dim::Time(), 0.0);
    p.Finish();
  } else if (const ConfigNode* table = r.Node("table")) {
    MapReader p(*table, r.what() + " table");
    f.kind = TimeFunction::Kind::kTable;
    const auto& ts = RequireSeq(p.RequiredNode("time"), "time").items();
    const auto& vs = RequireSeq(p.RequiredNode("value"), "value").items();
    if (ts.empty()) p.Fail("time", "list at least one time");
    if (ts.size() != vs.size())
      p.Fail("value",
             fmt::format("give one value per time ({} times, {} values)", ts.size(), vs.size()));
    for (size_t k = 0; k < ts.size(); ++k) {
      const double t = ScalarQuantity(ts[k], "time", dim::Time());
      if (!(t >= 0))
        throw InputError(ts[k].mark(), "table times must not be negative", "time", ts[k].scalar());
      if (k > 0 && !(t > f.times.back()))
        throw InputError(ts[k].mark(),
                         fmt::format("table times must ascend strictly (this one follows {:.6g} s)",
                                     f.times.back()),
                         "time", ts[k].scalar());
      f.times.push_back(t);
      f.values.push_back(ScalarQuantity(vs[k], "value", d));
    }
    p.Finish();
  }
  return f;
}

class TimeSimulationModule final : public AnalysisModule {
 public:
  std::string_view name() const override { return "time_simulation"; }
  AnalysisStage stage() const override { return AnalysisStage::kClosedLoop; }
  double TopSpeed(const AnalysisOptions& options) const override {
    return static_cast<const TimeSimulationOptions&>(options).profile.Max();
  }

  std::unique_ptr<AnalysisOptions> Parse(const ConfigNode& block,
                                         const Study& study) const override {
    auto out = std::make_unique<TimeSimulationOptions>();
    TimeSimulationOptions& o = *out;
    MapReader c(block, "analyses.time_simulation");
    o.duration = c.Positive("duration", dim::Time());
    const ConfigNode* sp = c.Node("speed");
    if (sp && sp->IsMap()) {
      MapReader pr(*sp, "analyses.time_simulation.speed");
      SpeedProfile& p = o.profile;
      if (pr.Has("time")) {
        const auto& ts = RequireSeq(pr.RequiredNode("time"), "time").items();
        const auto& vs = RequireSeq(pr.RequiredNode("speed"), "speed").items();
        if (ts.size() < 2 || ts.size() != vs.size())
          pr.Fail("speed", "give the speed at two or more times (one value per time)");
        p.times.clear();
        p.speeds.clear();
        for (size_t k = 0; k < ts.size(); ++k) {
          const double t = ScalarQuantity(ts[k], "time", dim::Time());
          if (!(t >= 0) || (k > 0 && !(t > p.times.back())))
            throw InputError(ts[k].mark(), "speed table times must be >= 0 and ascend strictly",
                             "time", ts[k].scalar());
          const double v = ScalarQuantity(vs[k], "speed", dim::Frequency());
          if (!(v >= 0))
            throw InputError(vs[k].mark(), "speeds must not be negative", "speed", vs[k].scalar());
          p.times.push_back(t);
          p.speeds.push_back(v);
        }
      } else {
        const double from = pr.NonNegative("from", dim::Frequency(), 0.0);
        const double to = pr.Quantity("to", dim::Frequency());
        if (!(to >= 0)) pr.Fail("to", "must not be negative");
        const double rate = pr.Positive("rate", dim::Frequency() / dim::Time());
        const double start = pr.NonNegative("start", dim::Time(), 0.0);
        if (to == from) pr.Fail("to", "equals 'from': give a constant speed instead");
        p.times = {0.0, start, start + std::abs(to - from) / rate};
        p.speeds = {from, from, to};
        if (start == 0.0) {
          p.times.erase(p.times.begin());
          p.speeds.erase(p.speeds.begin());
        }
      }
      const double range = p.Max() - p.Min();
      o.speed_step = pr.Positive("step", dim::Frequency(), range / 200.0);
      if (range / o.speed_step > 2000)
        pr.Fail("step",
                fmt::format("{:.0f} matrices over the range; at most 2000", range / o.speed_step));
      pr.Finish();
      o.speed = p.speeds.front();
    } else {
      o.speed = c.NonNegative("speed", dim::Frequency(), 0.0);
      o.profile.speeds = {o.speed};
    }
    o.output_step = c.Positive("output_step", dim::Time(), o.duration / 1000.0);
    if (o.output_step > o.duration) c.Fail("output_step", "longer than the duration");
    if (o.duration / o.output_step > 1e6)
      c.Fail("output_step", fmt::format("{:.3g} samples; at most 1,000,000 (a longer output_step)",
                                        o.duration / o.output_step));
    if (const ConfigNode* t = c.Node("tolerances")) {
      MapReader tr(*t, "analyses.time_simulation.tolerances");
      o.relative_tolerance = tr.Positive("relative", dim::None(), o.relative_tolerance);
      if (!(o.relative_tolerance < 1e-2) || !(o.relative_tolerance >= 1e-14))
        tr.Fail("relative", "between 1e-14 and 1e-2");
      o.displacement_tolerance =
          tr.Positive("displacement", dim::Length(), o.displacement_tolerance);
      o.state_tolerance = tr.Positive("states", dim::None(), o.state_tolerance);
      tr.Finish();
    }
    if (const ConfigNode* g = c.Node("integrator")) {
      MapReader gr(*g, "analyses.time_simulation.integrator");
      o.max_order = gr.Int("max_order", o.max_order);
      if (o.max_order < 1 || o.max_order > 5) gr.Fail("max_order", "a BDF order from 1 to 5");
      gr.Finish();
    }
    std::vector<int> force_nodes, output_nodes;
    DefaultSignalNodes(study.bearings, &force_nodes, &output_nodes);
    const int total = study.model.NodeCount();
    std::vector<std::string> in_names = {"acceleration.x", "acceleration.y"};
    for (const auto& x : ClosedLoopInputs(study.bearings, force_nodes)) in_names.push_back(x.name);
    const auto unknown = [](MapReader& r, const std::string& key, const std::string& name,
                            const std::vector<std::string>& list, const char* what) {
      const std::string hint = ClosestMatch(name, list);
      r.Fail(key, fmt::format("no {} '{}' (any force.n<N>.x|y and node<N>.x|y with N a node of "
                              "the model, or e.g. '{}'){}",
                              what, name, list.size() > 2 ? list[2] : list.front(),
                              hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint)));
    };
    if (const ConfigNode* ins = c.Node("inputs")) {
      for (const auto& item : RequireSeq(*ins, "inputs").items()) {
        MapReader r(item, "time_simulation input");
        TimeInput in;
        in.signal = r.String("signal");
        const int node = SignalNode(in.signal, "force.n", total);
        if (node >= 0) {
          if (std::find(o.force_nodes.begin(), o.force_nodes.end(), node) == o.force_nodes.end())
            o.force_nodes.push_back(node);
        } else if (std::find(in_names.begin(), in_names.end(), in.signal) == in_names.end()) {
          unknown(r, "signal", in.signal, in_names, "input");
        }
        in.function = ParseFunction(r, InputDimension(in.signal));
        r.Finish();
        o.inputs.push_back(in);
      }
    }
    o.imbalance = c.Bool("imbalance", false);
    if (o.imbalance && study.disturbances.imbalance.empty())
      c.Fail("imbalance", "the study has no disturbances.imbalance");
    o.runout = c.Bool("runout", false);
    if (o.runout && study.disturbances.runout.empty())
      c.Fail("runout", "the study has no disturbances.runout");
    o.nonlinear_actuator = c.Choice("actuator", {"linear", "nonlinear"}, "linear") == "nonlinear";
    if (const ConfigNode* s = c.Node("saturation")) {
      MapReader sr(*s, "analyses.time_simulation.saturation");
      o.voltage_saturation = sr.Bool("voltage", false);
      if (o.voltage_saturation)
        for (const auto& b : study.bearings)
          if (!(b.amplifier.max_voltage > 0))
            sr.Fail("voltage",
                    fmt::format("bearing '{}' has no amplifier max_voltage to clip at", b.name));
      o.current_saturation = sr.Bool("current", false);
      if (o.current_saturation)
        for (const auto& b : study.bearings)
          if (!(b.amplifier.max_current > b.actuator.bias_current))
            sr.Fail("current", fmt::format("bearing '{}' has no amplifier max_current above its "
                                           "bias current to limit at",
                                           b.name));
      sr.Finish();
    }
    if (const ConfigNode* cb = c.Node("catcher")) {
      MapReader cr(*cb, "analyses.time_simulation.catcher");
      CatcherOptions& k = o.catcher;
      k.enabled = true;
      k.stiffness = cr.Positive("stiffness", dim::Stiffness());
      k.damping = cr.NonNegative("damping", dim::Damping(), 0.0);
      k.friction = cr.NonNegative("friction", dim::None(), 0.0);
      k.journal_radius = cr.NonNegative("journal_radius", dim::Length(), 0.0);
      k.inner_surface = cr.Choice("surface", {"outer", "inner"}, "outer") == "inner";
      if (cr.Has("clearance")) {
        k.clearance = cr.Positive("clearance", dim::Length());
      } else {
        for (const auto& b : study.bearings)
          if (!(b.catcher_clearance > 0))
            cr.Fail("stiffness",
                    fmt::format("bearing '{}' has no catcher_clearance: give it there or as "
                                "catcher.clearance",
                                b.name));
      }
      cr.Finish();
    }
    // The contact's and the nonlinear force's reactions act on the stator.
    if (o.catcher.enabled || o.nonlinear_actuator)
      for (const auto& b : study.bearings)
        if (b.stator_node >= 0 && std::find(o.force_nodes.begin(), o.force_nodes.end(),
                                            b.stator_node) == o.force_nodes.end())
          o.force_nodes.push_back(b.stator_node);
    std::vector<std::string> out_names;
    for (const auto& x : ClosedLoopOutputs(study.bearings, {})) out_names.push_back(x.name);
    if (const ConfigNode* os = c.Node("outputs")) {
      for (const auto& item : RequireSeq(*os, "outputs").items()) {
        const std::string name = ScalarString(item, "outputs");
        const int node = SignalNode(name, "node", total);
        if (node >= 0) {
          if (std::find(o.output_nodes.begin(), o.output_nodes.end(), node) == o.output_nodes.end())
            o.output_nodes.push_back(node);
        } else if (std::find(out_names.begin(), out_names.end(), name) == out_names.end()) {
          const std::string hint = ClosestMatch(name, out_names);
          throw InputError(item.mark(),
                           fmt::format("no output '{}'{}", name,
                                       hint.empty() ? fmt::format(" (e.g. '{}')", out_names[0])
                                                    : fmt::format("; did you mean '{}'?", hint)),
                           "outputs", name);
        }
        if (std::find(o.outputs.begin(), o.outputs.end(), name) != o.outputs.end())
          throw InputError(item.mark(), "output listed twice", "outputs", name);
        o.outputs.push_back(name);
      }
    } else {
      for (const auto& b : study.bearings)
        for (int a = 0; a < 2; ++a) {
          o.outputs.push_back(signal_name::Disp(b.name, a));
          o.outputs.push_back(signal_name::Current(b.name, a));
          o.outputs.push_back(signal_name::Voltage(b.name, a));
        }
    }
    if (o.outputs.empty()) c.Fail("outputs", "list at least one output");
    o.settling_band = c.Positive("settling_band", dim::None(), o.settling_band);
    if (const ConfigNode* in = c.Node("initial")) {
      MapReader ir(*in, "analyses.time_simulation.initial");
      o.initial_mode_hz = ir.Positive("mode", dim::Frequency()) / (2 * kPi);
      o.initial_amplitude = ir.Positive("amplitude", dim::Length(), o.initial_amplitude);
      ir.Finish();
    }
    if (!(o.settling_band < 1)) c.Fail("settling_band", "a fraction below 1 (e.g. 5 %)");
    o.sampled = c.Choice("digital", {"delay_model", "sampled"}, "delay_model") == "sampled";
    if (o.sampled) {
      double period = -1.0;
      for (const ControllerSpec& k : study.controllers) {
        if (!k.digital.enabled())
          c.Fail("digital", "'sampled' needs digital controllers (a sample_rate on every one)");
        if (period >= 0 && k.digital.SamplePeriod() != period)
          c.Fail("digital", "'sampled' needs one sample rate for every controller");
        period = k.digital.SamplePeriod();
      }
      if (o.initial_mode_hz > 0)
        c.Fail("digital", "'sampled' does not start in a mode (initial.mode: the delay model's)");
    }
    c.Finish();
    if (study.bearings.empty())
      throw InputError(block.mark(), "time_simulation needs magnetic bearings and controllers",
                       "time_simulation", "");
    return out;
  }

  void SignalNodes(const AnalysisOptions& options, std::vector<int>* force_nodes,
                   std::vector<int>* output_nodes) const override {
    const auto& o = static_cast<const TimeSimulationOptions&>(options);
    force_nodes->insert(force_nodes->end(), o.force_nodes.begin(), o.force_nodes.end());
    output_nodes->insert(output_nodes->end(), o.output_nodes.begin(), o.output_nodes.end());
  }

  std::unique_ptr<AnalysisOutput> Run(const AnalysisOptions& options,
                                      const AnalysisRunContext& context) const override;

  std::vector<std::string> MetricNames(const AnalysisOptions& options) const override {
    const auto& o = static_cast<const TimeSimulationOptions&>(options);
    std::vector<std::string> names = {"time.displacement_peak_um", "time.displacement_final_um",
                                      "time.voltage_peak_V", "time.current_peak_A"};
    if (!o.periodic()) names.push_back("time.settling_time_s");
    if (o.voltage_saturation) {
      names.push_back("time.saturation_time_s");
      names.push_back("time.saturation_events");
    }
    if (o.current_saturation) names.push_back("time.current_limit_time_s");
    if (o.catcher.enabled) {
      names.push_back("time.contact_count");
      names.push_back("time.contact_force_peak_N");
      names.push_back("time.penetration_peak_um");
    }
    return names;
  }

  void AddMetrics(const AnalysisOutput& output, MetricMap* metrics) const override {
    const auto& r = static_cast<const TimeSimulationOutput&>(output);
    (*metrics)["time.displacement_peak_um"] = 1e6 * r.displacement_peak;
    (*metrics)["time.displacement_final_um"] = 1e6 * r.displacement_final;
    (*metrics)["time.voltage_peak_V"] = r.voltage_peak;
    (*metrics)["time.current_peak_A"] = r.current_peak;
    if (r.settling_defined) (*metrics)["time.settling_time_s"] = r.settling_time;
    if (r.saturation_modelled) {
      (*metrics)["time.saturation_time_s"] = r.saturation_time_max;
      (*metrics)["time.saturation_events"] = r.saturation_events;
    }
    if (r.current_limit_modelled)
      (*metrics)["time.current_limit_time_s"] = r.current_limit_time_max;
    if (r.catchers_modelled) {
      (*metrics)["time.contact_count"] = r.contact_count;
      (*metrics)["time.contact_force_peak_N"] = r.contact_force_peak;
      (*metrics)["time.penetration_peak_um"] = 1e6 * r.penetration_peak;
    }
  }

  void Write(const AnalysisOutput& output, const std::string& dir,
             nlohmann::json* summary) const override;

  std::vector<ReportSection> Report(const ReportContext& context,
                                    nlohmann::json* data) const override;

  std::string ReportScript() const override {
    return JoinChunks(embedded::kModuleJs_time_simulation_chunks,
                      embedded::kModuleJs_time_simulation_count);
  }
};

}  // namespace

std::unique_ptr<AnalysisOutput> TimeSimulationModule::Run(const AnalysisOptions& options,
                                                          const AnalysisRunContext& context) const {
  const auto& o = static_cast<const TimeSimulationOptions&>(options);
  if (!context.loop || !context.solver)
    throw std::logic_error("time_simulation: run without the closed loop");
  const ClosedLoopDefinition& def = *context.loop;
  const ClosedLoopModalSolver& solver = *context.solver;
  const Study& study = context.study;
  auto out = std::make_unique<TimeSimulationOutput>();
  TimeSimulationOutput& res = *out;
  res.speed = o.speed;
  res.profile = o.profile;
  res.duration = o.duration;
  res.relative_tolerance = o.relative_tolerance;

  // The loop is integrated in segments of constant controller schedule: a
  // notch that switches on or off changes the controller's states, so each
  // segment has its own state-space model and the state is carried across a
  // switch (TransferControllerStates). Within a segment the reduced loop is
  // x' = A x + B u, y = C x + D u, x_full = T x; over a speed profile its
  // matrices at a grid of speeds (the basis, so the structural states, are
  // the same at every speed), linear between grid speeds: exact for the
  // gyroscopic and circulatory terms, which are affine in the speed, and
  // O(step^2) for tracking notches.
  const auto schedule = [&](double w) {
    std::vector<bool> s;
    for (const ControllerSpec& c : def.controllers)
      for (const NotchSpec& nt : c.notches) s.push_back(nt.OnAt(w, c.min_tracking_frequency));
    return s;
  };
  std::vector<double> cuts = {0.0};
  if (!o.profile.constant()) {
    std::vector<double> switch_speeds;
    for (const ControllerSpec& c : def.controllers)
      for (const NotchSpec& nt : c.notches) {
        if (nt.on_from > 0) switch_speeds.push_back(nt.on_from);
        if (nt.on_to > 0) switch_speeds.push_back(nt.on_to);
        if (nt.tracking && c.min_tracking_frequency > 0)
          switch_speeds.push_back(c.min_tracking_frequency / nt.harmonic);
      }
    const SpeedProfile& p = o.profile;
    for (size_t k = 0; k + 1 < p.times.size(); ++k) {
      const double v0 = p.speeds[k], v1 = p.speeds[k + 1];
      if (v0 == v1) continue;
      for (double sw : switch_speeds)
        if (sw >= std::min(v0, v1) && sw <= std::max(v0, v1)) {
          const double t = p.times[k] + (sw - v0) / (v1 - v0) * (p.times[k + 1] - p.times[k]);
          if (t > 0 && t < o.duration) cuts.push_back(t);
        }
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  }
  cuts.push_back(o.duration);
  // Merge neighbours of one schedule (a switch speed touched, not crossed).
  std::vector<double> bounds = {0.0};
  for (size_t k = 1; k < cuts.size(); ++k) {
    const bool last = k + 1 == cuts.size();
    if (!last && schedule(o.profile.At(0.5 * (cuts[k - 1] + cuts[k]))) ==
                     schedule(o.profile.At(0.5 * (cuts[k] + cuts[k + 1]))))
      continue;
    bounds.push_back(cuts[k]);
  }

  struct Axis {
    std::string name;
    int disp = -1, current = -1, voltage = -1, command = -1, ctrl_in = -1, ic = -1, z = -1;
    int xc = -1, nxc = 0;  // the controller's states (first index, count)
    int iforce = -1;       // the state of the current the force follows (ie with eddy currents)
    int cmd_in = -1;       // sampled controllers: the plant's command input
    double L = 0.0, vmax = 0.0, bias = 0.0, ga = 0.0, kpa = 0.0, imax = 0.0;
    double Ki = 0.0, Ks = 0.0;
    int bearing = 0;
    double R = 0.0, Kb = 0.0;
    Eigen::RowVectorXd gap;       // the rotor-minus-stator displacement along the axis
    Eigen::RowVectorXd gap_rate;  // its velocity
    Eigen::VectorXd force;        // the state rates of a unit force along the axis on the rotor
  };
  // Catcher bearings: per bearing, the rotor-minus-stator displacement and
  // velocity (global x, y) as rows over the state, and the force inputs of
  // the contact force on the rotor (its reaction on the stator).
  struct Catcher {
    std::string bearing;
    double clearance = 0.0;
    Eigen::MatrixXd Tr, Tv;  // 2 x n
    Eigen::MatrixXd Bf;      // n x 2
  };
  struct Segment {
    double t0 = 0.0, t1 = 0.0, w_mid = 0.0;
    std::vector<bool> schedule;
    std::vector<double> grid;
    std::vector<Eigen::MatrixXd> As, Bs, Cs, Ds;
    Eigen::MatrixXd T;
    ClosedLoopBlocks blocks;
    int n = 0;
    std::vector<Axis> axes;
    std::vector<Catcher> catchers;
    Eigen::VectorXd b_acc[2];
  };
  const int m = std::min(solver.retained_modes(), solver.check_modes());
  // Translational free DOFs (x, y of every node).
  std::vector<int> trans[2];
  for (int node = 0; node < def.nodes; ++node)
    for (int a = 0; a < 2; ++a) {
      const int dof = def.free_index.at(4 * node + a);
      if (dof >= 0) trans[a].push_back(dof);
    }
  const auto find_state = [](const std::vector<SignalInfo>& list, const std::string& name) {
    for (size_t k = 0; k < list.size(); ++k)
      if (list[k].name == name) return static_cast<int>(k);
    return -1;
  };
  // The speed the model of a segment is evaluated at for a speed w of its
  // range: w itself unless w is a switch speed at the segment's end, where the
  // schedule is the neighbour's; then w moved into the segment by 1e-9.
  const auto model_speed = [&](const Segment& s, double w) {
    if (schedule(w) == s.schedule) return w;
    const double v = w + std::copysign(1e-9 * std::max(1.0, std::abs(w)), s.w_mid - w);
    if (schedule(v) != s.schedule)
      throw std::logic_error(fmt::format(
          "time_simulation: the notch schedule at {:.6g} rad/s is not its segment's", w));
    return v;
  };
  const auto build = [&](double t0, double t1) {
    Segment s;
    s.t0 = t0;
    s.t1 = t1;
    s.w_mid = o.profile.At(0.5 * (t0 + t1));
    s.schedule = schedule(s.w_mid);
    double lo = std::min(o.profile.At(t0), o.profile.At(t1));
    double hi = std::max(o.profile.At(t0), o.profile.At(t1));
    for (size_t k = 0; k < o.profile.times.size(); ++k)
      if (o.profile.times[k] > t0 && o.profile.times[k] < t1) {
        lo = std::min(lo, o.profile.speeds[k]);
        hi = std::max(hi, o.profile.speeds[k]);
      }
    const int steps =
        hi > lo ? std::max(1, static_cast<int>(std::ceil((hi - lo) / o.speed_step - 1e-9))) : 0;
    for (int k = 0; k <= steps; ++k) {
      const double wk = k == steps ? hi : lo + k * (hi - lo) / steps;
      Eigen::MatrixXd Bk, Ck, Dk;
      s.As.push_back(o.sampled ? solver.ReducedOpenMatrix(model_speed(s, wk), 0, &Bk, &Ck, &Dk,
                                                          k == 0 ? &s.T : nullptr)
                               : solver.ReducedMatrix(model_speed(s, wk), 0, &Bk, &Ck, &Dk,
                                                      k == 0 ? &s.T : nullptr));
      if (s.As.back().rows() != s.As.front().rows())
        throw std::runtime_error(fmt::format(
            "time_simulation: the loop's state count changes at {:.0f} rpm", RadPerSecToRpm(wk)));
      s.Bs.push_back(Bk);
      s.Cs.push_back(Ck);
      s.Ds.push_back(Dk);
      s.grid.push_back(wk);
    }
    s.blocks = AssembleClosedLoop(def, model_speed(s, s.grid.front()),
                                  o.sampled ? ControllerForm::kOpen : ControllerForm::kStates);
    s.n = static_cast<int>(s.As.front().rows());
    const ClosedLoopBlocks& blocks = s.blocks;
    const int nq = blocks.nq();
    if (s.Bs.front().cols() != static_cast<Eigen::Index>(blocks.inputs.size()) ||
        s.Cs.front().rows() != static_cast<Eigen::Index>(blocks.outputs.size()) ||
        s.n != 2 * m + blocks.nw())
      throw std::logic_error("time_simulation: reduced model and signal lists disagree");
    // The inertial load of the ground's acceleration, -M r a, on the modal
    // states' rates.
    const Eigen::MatrixXd phi = s.T.block(nq, m, nq, m);  // q' = Phi eta'
    const Eigen::LLT<Eigen::MatrixXd> mr(phi.transpose() * (blocks.M * phi));
    for (int a = 0; a < 2; ++a) {
      Eigen::VectorXd r = Eigen::VectorXd::Zero(nq);
      for (int dof : trans[a]) r(dof) = 1.0;
      const Eigen::VectorXd f = -(blocks.M * r);
      s.b_acc[a] = Eigen::VectorXd::Zero(s.n);
      s.b_acc[a].segment(m, m) = mr.solve(phi.transpose() * f);
    }
    // Per bearing: the rotor-minus-stator displacement and velocity (global
    // x, y) as rows over the state, and the state rates of a force on the
    // rotor (its reaction on the stator).
    std::vector<Catcher> rel;
    const bool relative = o.catcher.enabled || o.nonlinear_actuator;
    for (const BearingSpec& b : def.bearings) {
      if (!relative) break;
      Catcher c;
      c.bearing = b.name;
      c.clearance = o.catcher.clearance > 0 ? o.catcher.clearance : b.catcher_clearance;
      c.Tr = Eigen::MatrixXd::Zero(2, s.n);
      c.Tv = Eigen::MatrixXd::Zero(2, s.n);
      c.Bf = Eigen::MatrixXd::Zero(s.n, 2);
      const Eigen::MatrixXd& B = s.Bs.front();
      for (int a = 0; a < 2; ++a) {
        const int rd = def.free_index.at(4 * b.rotor_node + a);
        if (rd >= 0) {
          c.Tr.row(a) += s.T.row(rd);
          c.Tv.row(a) += s.T.row(nq + rd);
        }
        c.Bf.col(a) += B.col(SignalIndex(blocks.inputs, signal_name::Force(b.rotor_node, a)));
        if (b.stator_node >= 0) {
          const int sd = def.free_index.at(4 * b.stator_node + a);
          if (sd >= 0) {
            c.Tr.row(a) -= s.T.row(sd);
            c.Tv.row(a) -= s.T.row(nq + sd);
          }
          c.Bf.col(a) -= B.col(SignalIndex(blocks.inputs, signal_name::Force(b.stator_node, a)));
        }
      }
      rel.push_back(c);
    }
    // Per bearing axis: its voltage output, current output, coil current
    // state and inductance (saturation), bias (peak current), controller and
    // the actuator's force.
    for (size_t bi = 0; bi < def.bearings.size(); ++bi) {
      const BearingSpec& b = def.bearings[bi];
      const Actuator act(b.actuator);
      for (int a = 0; a < 2; ++a) {
        Axis x;
        x.bearing = static_cast<int>(bi);
        if (relative) {
          const double angle = b.frame_angle + (a == 0 ? 0.0 : 0.5 * kPi);
          const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
          x.gap = dir.transpose() * rel[bi].Tr;
          x.gap_rate = dir.transpose() * rel[bi].Tv;
          x.force = rel[bi].Bf * dir;
        }
        x.R = act.Resistance();
        x.Kb = act.BackEmfCoefficient();
        x.Ki = act.Ki();
        x.Ks = act.Ks();
        x.name = signal_name::Axis(b.name, a);
        x.disp = SignalIndex(blocks.outputs, signal_name::Disp(b.name, a));
        x.current = SignalIndex(blocks.outputs, signal_name::Current(b.name, a));
        x.voltage = SignalIndex(blocks.outputs, signal_name::Voltage(b.name, a));
        x.command = SignalIndex(blocks.outputs, signal_name::Command(b.name, a));
        x.ctrl_in = SignalIndex(blocks.outputs, signal_name::CtrlIn(b.name, a));
        if (o.sampled) x.cmd_in = SignalIndex(blocks.inputs, signal_name::CommandIn(b.name, a));
        x.ic = 2 * m + SignalIndex(blocks.w_states, x.name + ".ic");
        x.z = 2 * m + SignalIndex(blocks.w_states, x.name + ".current_loop_integral");
        const int ie = find_state(blocks.w_states, x.name + ".eddy_current");
        x.iforce = ie >= 0 ? 2 * m + ie : x.ic;
        x.xc = find_state(blocks.w_states, x.name + ".controller.0");
        while (x.xc >= 0 &&
               find_state(blocks.w_states, fmt::format("{}.controller.{}", x.name, x.nxc)) >= 0)
          ++x.nxc;
        x.L = act.Inductance();
        x.vmax = b.amplifier.max_voltage;
        x.bias = b.actuator.bias_current;
        const Amplifier amp(b.amplifier, act.Resistance(), act.Inductance());
        x.ga = amp.gain();
        x.kpa = amp.LoopGain();
        x.imax = b.amplifier.max_current - b.actuator.bias_current;  // control current limit
        s.axes.push_back(x);
      }
    }
    if (o.catcher.enabled) s.catchers = rel;
    return s;
  };
  Segment seg = build(bounds[0], bounds[1]);
  const Segment* S = &seg;  // the segment being integrated
  const ClosedLoopBlocks& blocks0 = seg.blocks;
  const std::vector<SignalInfo> inputs = blocks0.inputs, outputs = blocks0.outputs;
  res.reduced_states = seg.n;
  res.structural_modes = m;
  const int nu = static_cast<int>(inputs.size());
  const int na = static_cast<int>(seg.axes.size());
  const int nc = static_cast<int>(seg.catchers.size());

  // Where the speed at t sits in the segment's grid: index k and weight s of k + 1.
  int gk = 0;
  double gs = 0.0, wt = o.speed;
  const auto locate = [&](double t) {
    wt = o.profile.At(t);
    gk = 0;
    gs = 0.0;
    const std::vector<double>& grid = S->grid;
    if (grid.size() == 1) return;
    const double h = (grid.back() - grid.front()) / static_cast<double>(grid.size() - 1);
    gk =
        std::clamp(static_cast<int>((wt - grid.front()) / h), 0, static_cast<int>(grid.size()) - 2);
    gs = std::clamp((wt - grid[gk]) / (grid[gk + 1] - grid[gk]), 0.0, 1.0);
  };
  // M x at the located speed for a grid of matrices M.
  const auto lerp_mul = [&](const std::vector<Eigen::MatrixXd>& M, const Eigen::VectorXd& x) {
    Eigen::VectorXd y = M[gk] * x;
    if (gs > 0) y += gs * (M[gk + 1] * x - y);
    return y;
  };
  const auto lerp_row = [&](const std::vector<Eigen::MatrixXd>& M, int row,
                            const Eigen::VectorXd& x) {
    const double a = M[gk].row(row).dot(x);
    return gs > 0 ? a + gs * (M[gk + 1].row(row).dot(x) - a) : a;
  };
  // The row itself at the located speed (for the Jacobian).
  const auto row_at = [&](const std::vector<Eigen::MatrixXd>& M, int row) {
    Eigen::RowVectorXd r = M[gk].row(row);
    if (gs > 0) r += gs * (M[gk + 1].row(row) - r);
    return r;
  };

  // Inputs as functions of time.
  struct Driven {
    int input = -1, accel = -1;  // an input index, or an acceleration axis
    TimeFunction f;
  };
  std::vector<Driven> driven;
  std::vector<double> breaks;
  for (const TimeInput& in : o.inputs) {
    Driven d;
    d.f = in.function;
    if (in.signal == "acceleration.x")
      d.accel = 0;
    else if (in.signal == "acceleration.y")
      d.accel = 1;
    else
      d.input = SignalIndex(inputs, in.signal);
    for (double b : d.f.Breakpoints()) breaks.push_back(b);
    driven.push_back(d);
  }
  for (double t : o.profile.times) breaks.push_back(t);  // the profile's corners
  // amplitude (x Omega^2 for imbalance) cos(order phi(t) + phase), phi the
  // rotor's angle (Omega t at a constant speed).
  const std::vector<DisturbanceLine> harmonics = DisturbanceLines(
      def, inputs, o.imbalance ? study.disturbances.imbalance : std::vector<ImbalanceSpec>{},
      o.runout ? study.disturbances.runout : std::vector<RunoutSpec>{});
  Eigen::VectorXd u(nu);
  double acc[2] = {0, 0};
  // Sampled controllers: the commands held by the DAC (one per axis).
  std::vector<double> held(seg.axes.size(), 0.0);
  const auto input_at = [&](double t) {
    u.setZero();
    acc[0] = acc[1] = 0.0;
    if (o.sampled)
      for (size_t j = 0; j < held.size(); ++j) u(S->axes[j].cmd_in) = held[j];
    for (const Driven& d : driven) {
      const double v = d.f.Value(t);
      if (d.accel >= 0)
        acc[d.accel] += v;
      else
        u(d.input) += v;
    }
    locate(t);
    if (!harmonics.empty()) {
      const double angle = o.profile.constant() ? o.speed * t : o.profile.Angle(t);
      for (const DisturbanceLine& h : harmonics)
        u(h.input) +=
            h.amplitude * (h.imbalance ? wt * wt : 1.0) * std::cos(h.order * angle + h.phase);
    }
  };

  const bool clip = o.voltage_saturation, limit = o.current_saturation && !o.sampled;
  // The current loop's reference ga u of axis j (A).
  const auto reference = [&](int j, const Eigen::VectorXd& x) {
    const Axis& a = S->axes[j];
    return a.ga * (lerp_row(S->Cs, a.command, x) + lerp_row(S->Ds, a.command, u));
  };
  // The coil voltage of axis j (input_at(t) first: it sets u and the speed).
  const auto voltage = [&](int j, const Eigen::VectorXd& x) {
    const Axis& a = S->axes[j];
    return lerp_row(S->Cs, a.voltage, x) + lerp_row(S->Ds, a.voltage, u);
  };

  const CatcherOptions& co = o.catcher;
  // The contact force on the rotor (N, global x, y) at relative displacement
  // r and velocity v, and its normal part Fn: Hertz-free linear contact,
  // Fn = max(0, k delta + c delta'), delta = |r| - clearance, and Coulomb
  // friction mu Fn against the slip of the journal's surface (spin Omega R
  // plus the whirl velocity), regularised over 1 mm/s.
  const auto contact = [&](const Catcher& c, const Eigen::Vector2d& r, const Eigen::Vector2d& v,
                           double* normal) -> Eigen::Vector2d {
    const double e = r.norm(), delta = e - c.clearance;
    if (normal) *normal = 0.0;
    if (!(delta > 0) || !(e > 0)) return Eigen::Vector2d::Zero();
    const Eigen::Vector2d nv = r / e, tv(-nv(1), nv(0));
    const double fn = std::max(0.0, co.stiffness * delta + co.damping * nv.dot(v));
    if (normal) *normal = fn;
    // The rotor's surface at the contact moves at Omega R along +t (spin x
    // -> y) on an outer journal, along -t on an inside-out rotor's bore,
    // whose contact is on the far side.
    const double slip = tv.dot(v) + (co.inner_surface ? -1.0 : 1.0) * wt * co.journal_radius;
    return -fn * nv - co.friction * fn * std::tanh(slip / 1e-3) * tv;
  };

  // The actuator's nonlinear force (actuator: nonlinear): the force of
  // the two opposed magnets, k (i0 +- i)^2 / (ge -+ x cos a)^2
  // (magnetics/actuator.h Actuator::Force), in place of its linearisation
  // Ki i + Ks x, which the loop's matrices carry: the difference is applied
  // as a force along the axis on the rotor (its reaction on the stator).
  std::vector<Actuator> actuators;
  for (const BearingSpec& b : def.bearings) actuators.emplace_back(b.actuator);
  const bool nonlinear = o.nonlinear_actuator;
  // The run stops where a rotor closes kPoleStop of an axis's effective gap
  // (a located root); trial steps beyond it see the force at 0.95 of the gap.
  constexpr double kPoleStop = 0.9;
  const auto force_gap = [&](const Axis& a, const Eigen::VectorXd& x) {
    const double ge = actuators[a.bearing].effective_gap();
    return std::clamp(a.gap.dot(x), -0.95 * ge, 0.95 * ge);
  };
  bool halt = false;
  const auto force_excess = [&](const Axis& a, double g, double i) {
    return actuators[a.bearing].Force(g, i) - a.Ki * i - a.Ks * g;
  };
  // The flux linkage of the axis's coil pair as the control current sees
  // it, Lambda(x, i) = (lambda(x, i0 + i) - lambda(-x, i0 - i)) / 2 (one
  // coil's lambda from Actuator::FluxLinkage; the bias current held by its
  // loop), and the control current's rate it gives, (v - R i - dLambda/dx x')
  // / (dLambda/di), in excess of the linear loop's (v - R i - Kb x') / L
  // (dLambda/di = L and dLambda/dx = Kb at the bias point). dLambda/di does
  // not depend on i (lambda is linear in the current); dLambda/dx by central
  // differences.
  const auto flux = [&](const Axis& a, double g, double i) {
    const Actuator& act = actuators[a.bearing];
    return 0.5 * (act.FluxLinkage(g, a.bias + i) - act.FluxLinkage(-g, a.bias - i));
  };
  const auto rate_excess = [&](const Axis& a, double v, double i, double g, double gr) {
    const Actuator& act = actuators[a.bearing];
    const double li = 0.5 * (act.FluxLinkage(g, 1.0) + act.FluxLinkage(-g, 1.0));
    const double hg = 1e-6 * act.effective_gap();
    const double lx = (flux(a, g + hg, i) - flux(a, g - hg, i)) / (2 * hg);
    return (v - a.R * i - lx * gr) / li - (v - a.R * i - a.Kb * gr) / a.L;
  };
  // The coil voltage the amplifier applies (clipped at its supply when modelled).
  const auto applied = [&](int j, const Eigen::VectorXd& x) {
    const double v = voltage(j, x);
    return clip ? std::clamp(v, -S->axes[j].vmax, S->axes[j].vmax) : v;
  };

  OdeSystem sys;
  sys.rhs = [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
    input_at(t);
    *xdot = lerp_mul(S->As, x) + lerp_mul(S->Bs, u) + S->b_acc[0] * acc[0] + S->b_acc[1] * acc[1];
    if (clip)
      for (int j = 0; j < na; ++j) {
        const Axis& a = S->axes[j];
        const double v = voltage(j, x);
        const double s = std::clamp(v, -a.vmax, a.vmax);
        if (s != v) (*xdot)(a.ic) += (s - v) / a.L;
      }
    if (limit)
      for (int j = 0; j < na; ++j) {
        const Axis& a = S->axes[j];
        const double r = reference(j, x);
        const double dr = std::clamp(r, -a.imax, a.imax) - r;
        if (dr != 0.0) {
          (*xdot)(a.ic) += a.kpa * dr / a.L;
          (*xdot)(a.z) += dr;
        }
      }
    for (const Catcher& c : S->catchers) {
      const Eigen::Vector2d f = contact(c, c.Tr * x, c.Tv * x, nullptr);
      if (f(0) != 0.0 || f(1) != 0.0) *xdot += c.Bf * f;
    }
    if (nonlinear)
      for (int j = 0; j < na; ++j) {
        const Axis& a = S->axes[j];
        const double g = force_gap(a, x);
        *xdot += a.force * force_excess(a, g, x(a.iforce));
        (*xdot)(a.ic) += rate_excess(a, applied(j, x), x(a.ic), g, a.gap_rate.dot(x));
      }
  };
  sys.jacobian = [&](double t, const Eigen::VectorXd& x, Eigen::MatrixXd* J) {
    input_at(t);
    *J = S->As[gk];
    if (gs > 0) *J += gs * (S->As[gk + 1] - S->As[gk]);
    for (int j = 0; j < na; ++j) {
      const Axis& a = S->axes[j];
      if (clip && std::abs(voltage(j, x)) > a.vmax) J->row(a.ic) -= row_at(S->Cs, a.voltage) / a.L;
      if (limit && std::abs(reference(j, x)) > a.imax) {
        const Eigen::RowVectorXd dr = -a.ga * row_at(S->Cs, a.command);
        J->row(a.ic) += a.kpa * dr / a.L;
        J->row(a.z) += dr;
      }
    }
    // Contact: the force's derivative in (r, v) by central differences (the
    // force law is cheap and 4-dimensional), then the rank-2 update
    // Bf dF/d(r, v) [Tr; Tv].
    for (const Catcher& c : S->catchers) {
      const Eigen::Vector2d r = c.Tr * x, v = c.Tv * x;
      if (!(r.norm() > c.clearance)) continue;
      Eigen::Matrix<double, 2, 4> dF;
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector2d rp = r, rm = r, vp = v, vm = v;
        const double h = k < 2 ? 1e-9 * std::max(1.0, 1e3 * c.clearance) : 1e-6;
        if (k < 2) {
          rp(k) += h;
          rm(k) -= h;
        } else {
          vp(k - 2) += h;
          vm(k - 2) -= h;
        }
        dF.col(k) = (contact(c, rp, vp, nullptr) - contact(c, rm, vm, nullptr)) / (2 * h);
      }
      Eigen::MatrixXd Sm(4, S->n);
      Sm << c.Tr, c.Tv;
      *J += c.Bf * (dF * Sm);
    }
    // The nonlinear force's excess: its slopes in the gap and the current by
    // central differences (relative steps 1e-6; error ~1e-12 of the slope).
    if (nonlinear)
      for (const Axis& a : S->axes) {
        const double g = force_gap(a, x), i = x(a.iforce);
        const double hg = 1e-6 * actuators[a.bearing].effective_gap(), hi = 1e-6 * a.bias;
        const double dg = (force_excess(a, g + hg, i) - force_excess(a, g - hg, i)) / (2 * hg);
        const double di = (force_excess(a, g, i + hi) - force_excess(a, g, i - hi)) / (2 * hi);
        J->noalias() += a.force * (dg * a.gap);
        J->col(a.iforce) += di * a.force;
      }
    // The flux linkage's rate excess: its slopes in the voltage, current,
    // gap and gap velocity by central differences.
    if (nonlinear)
      for (int j = 0; j < na; ++j) {
        const Axis& a = S->axes[j];
        const double v = applied(j, x), i = x(a.ic), g = force_gap(a, x), gr = a.gap_rate.dot(x);
        const double hv = 1e-6 * std::max(1.0, std::abs(v)), hi = 1e-6 * a.bias;
        const double hg = 1e-6 * actuators[a.bearing].effective_gap();
        const double hr = 1e-6 * std::max(1e-3, std::abs(gr));
        const auto d = [&](double dv, double di, double dg, double dr, double h) {
          return (rate_excess(a, v + dv, i + di, g + dg, gr + dr) -
                  rate_excess(a, v - dv, i - di, g - dg, gr - dr)) /
                 (2 * h);
        };
        const bool clipped = clip && std::abs(voltage(j, x)) > a.vmax;
        if (!clipped) J->row(a.ic) += d(hv, 0, 0, 0, hv) * row_at(S->Cs, a.voltage);
        (*J)(a.ic, a.ic) += d(0, hi, 0, 0, hi);
        J->row(a.ic) += d(0, 0, hg, 0, hg) * a.gap + d(0, 0, 0, hr, hr) * a.gap_rate;
      }
  };
  std::vector<double> entered(na, -1.0);
  res.axes.clear();
  for (const Axis& x : seg.axes) res.axes.push_back(x.name);
  res.saturation_time.assign(na, 0.0);
  res.saturation_modelled = clip;
  res.catchers_modelled = nc > 0;
  for (const Catcher& c : seg.catchers) res.catchers.push_back({c.bearing, c.clearance});
  std::vector<bool> in_contact(nc, false);
  std::vector<double> contact_since(nc, 0.0);
  std::vector<double> limited(na, -1.0);
  res.current_limit_time.assign(na, 0.0);
  res.current_limit_first.assign(na, -1.0);
  res.current_limit_modelled = o.current_saturation;
  const int nr = (clip ? na : 0) + (limit ? na : 0) + nc + (nonlinear ? na : 0);
  if (nr > 0) {
    sys.roots = nr;
    sys.root_functions = [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd* g) {
      input_at(t);
      int k = 0;
      if (clip)
        for (int j = 0; j < na; ++j) (*g)(k++) = std::abs(voltage(j, x)) - S->axes[j].vmax;
      if (limit)
        for (int j = 0; j < na; ++j) (*g)(k++) = std::abs(reference(j, x)) - S->axes[j].imax;
      for (const Catcher& c : S->catchers) (*g)(k++) = (c.Tr * x).norm() - c.clearance;
      if (nonlinear)
        for (const Axis& a : S->axes)
          (*g)(k++) = std::abs(a.gap.dot(x)) - kPoleStop * actuators[a.bearing].effective_gap();
    };
    sys.on_root = [&](double t, const Eigen::VectorXd&, const std::vector<int>& crossed) {
      int k = 0;
      if (clip)
        for (int j = 0; j < na; ++j, ++k) {
          if (crossed[k] > 0 && entered[j] < 0) {
            entered[j] = t;
            ++res.saturation_events;
          } else if (crossed[k] < 0 && entered[j] >= 0) {
            res.saturation_time[j] += t - entered[j];
            entered[j] = -1.0;
          }
        }
      if (limit)
        for (int j = 0; j < na; ++j, ++k) {
          if (crossed[k] > 0 && limited[j] < 0) {
            limited[j] = t;
            if (res.current_limit_first[j] < 0) res.current_limit_first[j] = t;
            ++res.current_limit_events;
          } else if (crossed[k] < 0 && limited[j] >= 0) {
            res.current_limit_time[j] += t - limited[j];
            limited[j] = -1.0;
          }
        }
      for (int b = 0; b < nc; ++b, ++k) {
        if (crossed[k] > 0 && !in_contact[b]) {
          in_contact[b] = true;
          contact_since[b] = t;
          ++res.catchers[b].touchdowns;
          if (res.catchers[b].first_touchdown < 0) res.catchers[b].first_touchdown = t;
        } else if (crossed[k] < 0 && in_contact[b]) {
          in_contact[b] = false;
          res.catchers[b].contact_time += t - contact_since[b];
          ++res.catchers[b].separations;
        }
      }
      if (nonlinear)
        for (int a = 0; a < na; ++a, ++k)
          if (crossed[k] > 0 && !halt) {
            halt = true;
            res.pole_contact_time = t;
            res.pole_contact_axis = S->axes[a].name;
          }
    };
  }

  // Absolute tolerances: modal states resolved to `displacement` metres at
  // their largest translation; the other states to `states`.
  TimeIntegrationOptions io;
  io.relative_tolerance = o.relative_tolerance;
  io.max_order = o.max_order;
  const auto tolerances = [&](const Segment& s) {
    Eigen::VectorXd atol = Eigen::VectorXd::Constant(s.n, o.state_tolerance);
    for (int k = 0; k < m; ++k) {
      double a = 0.0;  // largest |Phi_ik| / S_k over the translations
      for (int dir = 0; dir < 2; ++dir)
        for (int dof : trans[dir]) a = std::max(a, std::abs(s.T(dof, k)));
      const double tol = a > 0 ? o.displacement_tolerance / a : o.displacement_tolerance;
      atol(k) = tol;
      atol(m + k) = tol;  // eta' = S_k (S eta)-scale: the same tolerance
    }
    return atol;
  };

  std::vector<int> out_index;
  for (const std::string& name : o.outputs) {
    out_index.push_back(SignalIndex(outputs, name));
    res.names.push_back(name);
    res.units.push_back(outputs[out_index.back()].unit);
  }
  for (const Catcher& c : seg.catchers) {  // the contact's normal force, after the outputs
    res.names.push_back("contact." + c.bearing);
    res.units.push_back("N");
  }
  std::vector<double> times;
  const int samples = static_cast<int>(std::llround(o.duration / o.output_step));
  for (int k = 1; k <= samples; ++k) times.push_back(std::min(k * o.output_step, o.duration));
  if (times.empty() || times.back() < o.duration) times.push_back(o.duration);
  res.time.reserve(times.size() + 1);
  std::vector<Eigen::VectorXd> rows;
  rows.reserve(times.size() + 1);
  std::vector<std::vector<double>> disp(na);  // per axis, for settling
  Eigen::VectorXd y(outputs.size());
  const auto observe = [&](double t, const Eigen::VectorXd& x) {
    input_at(t);
    y = lerp_mul(S->Cs, x) + lerp_mul(S->Ds, u);
    if (clip)
      for (int j = 0; j < na; ++j)
        y(S->axes[j].voltage) =
            std::clamp(y(S->axes[j].voltage), -S->axes[j].vmax, S->axes[j].vmax);
    res.time.push_back(t);
    Eigen::VectorXd row(out_index.size() + nc);
    for (size_t k = 0; k < out_index.size(); ++k) row(k) = y(out_index[k]);
    for (int b = 0; b < nc; ++b) {
      const Catcher& c = S->catchers[b];
      const Eigen::Vector2d r = c.Tr * x;
      double fn = 0.0;
      contact(c, r, c.Tv * x, &fn);
      row(static_cast<Eigen::Index>(out_index.size()) + b) = fn;
      auto& cr = res.catchers[b];
      cr.force_peak = std::max(cr.force_peak, fn);
      cr.penetration_peak = std::max(cr.penetration_peak, r.norm() - c.clearance);
    }
    rows.push_back(row);
    for (int j = 0; j < na; ++j) {
      const Axis& a = S->axes[j];
      disp[j].push_back(y(a.disp));
      res.voltage_peak = std::max(res.voltage_peak, std::abs(y(a.voltage)));
      res.current_peak = std::max(res.current_peak, a.bias + std::abs(y(a.current)));
    }
  };
  const int n = seg.n;
  const Eigen::MatrixXd& T = seg.T;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n);
  if (o.initial_mode_hz > 0) {
    // A free decay: the analysed loop's mode nearest the requested frequency.
    const GeneralEigenResult e = GeneralEigen(seg.As.front());
    if (e.info != 0) throw std::runtime_error("time_simulation: eigen-decomposition failed");
    int best = -1;
    for (int k = 0; k < n; ++k) {
      const double f = e.values(k).imag() / (2 * kPi);
      if (f <= 0) continue;
      if (best < 0 || std::abs(f - o.initial_mode_hz) <
                          std::abs(e.values(best).imag() / (2 * kPi) - o.initial_mode_hz))
        best = k;
    }
    if (best < 0) throw std::runtime_error("time_simulation: the loop has no oscillating mode");
    x0 = e.vectors.col(best).real();
    double largest = 0.0;  // the largest translation anywhere on the model
    for (int dir = 0; dir < 2; ++dir)
      for (int dof : trans[dir]) largest = std::max(largest, std::abs(T.row(dof).dot(x0)));
    if (!(largest > 0))
      throw std::runtime_error("time_simulation: the initial mode does not move the structure");
    x0 *= o.initial_amplitude / largest;
    res.initial_real = e.values(best).real();
    res.initial_imag = e.values(best).imag();
    res.notes.push_back(
        fmt::format("free decay from the loop's mode at {:.6g} Hz, damping ratio {:.4g}",
                    res.initial_imag / (2 * kPi), -res.initial_real / std::abs(e.values(best))));
  }
  // Sampled digital controllers (digital: sampled): at each sample instant
  // t_k = k T the controller input e_k (ctrl_in, the anti-aliased sensor
  // signal plus any injection) is read, the discrete controller (Tustin,
  // control/digital.h DiscretizeController) steps, u_k = Cd xc + Dd e_k,
  // xc <- Ad xc + Bd e_k, and the DAC holds u_k from t_k + tau on (tau: the
  // computation delay plus the amplifier's delay, exact), as the sampled-data
  // verdict models it (analysis/closed_loop_modal.h Analysed). The plant is
  // the kOpen loop (its command input driven by the held value); sample and
  // update instants are breakpoints. With saturation.current the held
  // command is limited at the DAC.
  const double Ts = o.sampled ? def.controllers[0].digital.SamplePeriod() : 0.0;
  std::vector<DiscreteStateSpace> dctl;
  std::vector<Eigen::VectorXd> xd;
  std::vector<double> tau;
  std::vector<std::deque<std::pair<double, double>>> pending(na);
  bool tracking = false;
  long next_sample = 0;
  double dspeed = o.speed;                      // the speed the controllers were discretised at
  std::vector<bool> dsched = schedule(dspeed);  // and their notch schedule there
  if (o.sampled) {
    for (int j = 0; j < na; ++j) {
      dctl.push_back(DiscretizeController(def.controllers[j], o.speed));
      xd.push_back(Eigen::VectorXd::Zero(dctl.back().states()));
      tau.push_back(def.controllers[j].digital.computation_delay +
                    def.bearings[j / 2].amplifier.delay);
      for (const NotchSpec& nt : def.controllers[j].notches) tracking |= nt.tracking;
    }
    for (long k = 1; k * Ts < o.duration; ++k) {
      breaks.push_back(k * Ts);
      for (double d : tau)
        if (d > 0) breaks.push_back(k * Ts + d);
    }
    for (double d : tau)
      if (d > 0) breaks.push_back(d);
    res.sample_rate_hz = 1.0 / Ts;
  }
  const auto hold = [&](int j, double t, double v) {  // the DAC's update
    held[j] = v;
    if (!o.current_saturation) return;
    const Axis& a = S->axes[j];
    const double lim = a.imax / a.ga;
    const bool at = std::abs(v) >= lim;
    if (at) held[j] = std::copysign(lim, v);
    if (at && limited[j] < 0) {
      limited[j] = t;
      if (res.current_limit_first[j] < 0) res.current_limit_first[j] = t;
      ++res.current_limit_events;
    } else if (!at && limited[j] >= 0) {
      res.current_limit_time[j] += t - limited[j];
      limited[j] = -1.0;
    }
  };
  const auto sample = [&](double t, const Eigen::VectorXd& x) {
    for (int j = 0; j < na; ++j)
      while (!pending[j].empty() &&
             (pending[j].front().first <= t || SameTime(pending[j].front().first, t))) {
        hold(j, pending[j].front().first, pending[j].front().second);
        pending[j].pop_front();
      }
    const double tk = static_cast<double>(next_sample) * Ts;
    if (!(SameTime(t, tk) || t > tk)) return;
    ++next_sample;
    ++res.samples_taken;
    input_at(t);
    const Eigen::VectorXd yk = lerp_mul(S->Cs, x) + lerp_mul(S->Ds, u);
    if (!o.profile.constant()) {
      // The speed moved: tracking notches re-discretised; a schedule switch
      // crossed since the last sample carries the states over block by block
      // (TransferDiscreteControllerStates) at this sample.
      const double w = o.profile.At(t);
      const bool switched = schedule(w) != dsched;
      if (switched || tracking)
        for (int j = 0; j < na; ++j) {
          if (switched)
            xd[j] = TransferDiscreteControllerStates(def.controllers[j], dspeed, w, xd[j],
                                                     yk(S->axes[j].ctrl_in));
          dctl[j] = DiscretizeController(def.controllers[j], w);
        }
      if (switched) dsched = schedule(w);
      dspeed = w;
    }
    for (int j = 0; j < na; ++j) {
      const DiscreteStateSpace& c = dctl[j];
      const double e = yk(S->axes[j].ctrl_in);
      double uk = c.D(0, 0) * e;
      if (c.states() > 0) {
        uk += c.C.row(0).dot(xd[j]);
        xd[j] = c.A * xd[j] + c.B.col(0) * e;
      }
      if (tau[j] > 0)
        pending[j].emplace_back(t + tau[j], uk);
      else
        hold(j, t, uk);
    }
  };
  if (o.sampled) {
    sys.on_breakpoint = sample;
    sample(0.0, x0);
  }

  // Integrate segment by segment; at a schedule switch the state is carried
  // into the next segment's model: the structural and the coil, sensor and
  // delay states by name, each controller's states by its blocks
  // (TransferControllerStates, at the controller input of that instant).
  const auto carry = [&](const Segment& from, const Segment& to, double t,
                         const Eigen::VectorXd& x) {
    Eigen::VectorXd xn = Eigen::VectorXd::Zero(to.n);
    xn.head(2 * m) = x.head(2 * m);
    for (size_t k = 0; k < to.blocks.w_states.size(); ++k) {
      const std::string& name = to.blocks.w_states[k].name;
      if (name.find(".controller.") != std::string::npos) continue;
      const int old = find_state(from.blocks.w_states, name);
      if (old < 0)
        throw std::logic_error("time_simulation: state " + name + " appears at a notch switch");
      xn(2 * m + static_cast<int>(k)) = x(2 * m + old);
    }
    const Segment* keep = S;
    S = &from;
    input_at(t);
    const Eigen::VectorXd yo = lerp_mul(from.Cs, x) + lerp_mul(from.Ds, u);
    S = keep;
    const double w = o.profile.At(t);
    for (int j = 0; j < na && !o.sampled; ++j) {  // sampled: the controllers are outside
      const Axis &a = from.axes[j], &b = to.axes[j];
      const Eigen::VectorXd xc =
          a.nxc > 0 ? Eigen::VectorXd(x.segment(2 * m + a.xc, a.nxc)) : Eigen::VectorXd();
      const Eigen::VectorXd xcn =
          TransferControllerStates(DelayModelController(def.controllers[j]), model_speed(from, w),
                                   model_speed(to, w), xc, yo(a.ctrl_in));
      if (xcn.size() != b.nxc)
        throw std::logic_error("time_simulation: controller states disagree at a notch switch");
      if (b.nxc > 0) xn.segment(2 * m + b.xc, b.nxc) = xcn;
    }
    return xn;
  };
  // Progress of long runs: a line at each tenth of the simulated time once
  // the run has taken 5 s of wall time.
  const auto wall0 = std::chrono::steady_clock::now();
  int decile = 0;
  Eigen::VectorXd x = x0;
  for (size_t si = 0; si + 1 < bounds.size(); ++si) {
    const double t0 = bounds[si], t1 = bounds[si + 1];
    std::vector<double> ts;
    for (double t : times)
      if (t > t0 && t <= t1) ts.push_back(t);
    const bool extra = ts.empty() || ts.back() < t1;  // the switch is not an output time
    if (extra) ts.push_back(t1);
    Eigen::VectorXd x_end = x;
    sys.size = S->n;
    io.absolute_tolerance = tolerances(*S);
    const TimeIntegrationStats st = IntegrateOde(
        sys, t0, x, ts, breaks, io,
        [&](double t, const Eigen::VectorXd& xs) {
          if (t == t1) x_end = xs;
          if ((t == t0 && si > 0) || (t == t1 && extra)) return;
          observe(t, xs);
          const int d = static_cast<int>(10.0 * t / o.duration);
          if (d > decile && d < 10) {
            decile = d;
            const double wall =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
            if (wall > 5.0)
              spdlog::info(
                  "time_simulation: {:.4g} of {:.4g} s simulated ({} %) at {:.0f} rpm, {:.0f} s "
                  "elapsed, about {:.0f} s to go",
                  t, o.duration, 10 * d, RadPerSecToRpm(wt), wall, wall * (o.duration - t) / t);
          }
        },
        [&] { return halt; });
    res.stats.steps += st.steps;
    res.stats.rhs_evaluations += st.rhs_evaluations;
    res.stats.jacobian_evaluations += st.jacobian_evaluations;
    res.stats.error_test_failures += st.error_test_failures;
    res.stats.restarts += st.restarts + (si > 0 ? 1 : 0);
    res.stats.roots += st.roots;
    if (halt) break;
    if (si + 2 < bounds.size()) {
      Segment next = build(t1, bounds[si + 2]);
      x = carry(seg, next, t1, x_end);
      TimeSimulationOutput::Switch sw;
      sw.time = t1;
      sw.speed = o.profile.At(t1);
      sw.states_before = seg.n;
      sw.states_after = next.n;
      std::vector<std::string> on, off;
      size_t k = 0;
      for (const ControllerSpec& c : def.controllers)
        for (size_t i = 0; i < c.notches.size(); ++i, ++k) {
          if (next.schedule[k] == seg.schedule[k]) continue;
          const std::string name =
              c.notches[i].name.empty() ? fmt::format("notch {}", i + 1) : c.notches[i].name;
          auto& list = next.schedule[k] ? on : off;
          if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
        }
      if (!on.empty()) sw.what = "on: " + fmt::format("{}", fmt::join(on, ", "));
      if (!off.empty())
        sw.what += (sw.what.empty() ? "" : "; ") + std::string("off: ") +
                   fmt::format("{}", fmt::join(off, ", "));
      res.switches.push_back(sw);
      seg = std::move(next);
      S = &seg;
    }
  }
  // The end of the run: the duration, or the sample after a pole contact.
  const double t_end = res.time.back();
  if (halt)
    spdlog::warn(
        "time_simulation: the rotor is pulled onto a pole at axis {} at {:.4g} s (it closed {:.0f} "
        "% of the effective magnetic gap; the run stops there)",
        res.pole_contact_axis, res.pole_contact_time, 100 * kPoleStop);
  if (halt)
    res.notes.push_back(fmt::format(
        "the run stopped at {:.6g} s: the rotor closed {:.0f} % of the effective magnetic gap "
        "at axis {} (pulled onto the pole: the force law is singular there)",
        res.pole_contact_time, 100 * kPoleStop, res.pole_contact_axis));
  for (int j = 0; j < na; ++j)
    if (entered[j] >= 0) res.saturation_time[j] += t_end - entered[j];
  for (int j = 0; j < na; ++j) {
    if (limited[j] >= 0) res.current_limit_time[j] += t_end - limited[j];
    res.current_limit_time_max = std::max(res.current_limit_time_max, res.current_limit_time[j]);
  }
  for (int b = 0; b < nc; ++b) {
    if (in_contact[b]) res.catchers[b].contact_time += t_end - contact_since[b];
    res.contact_count += res.catchers[b].touchdowns;
    res.contact_force_peak = std::max(res.contact_force_peak, res.catchers[b].force_peak);
    res.penetration_peak = std::max(res.penetration_peak, res.catchers[b].penetration_peak);
  }
  for (double st : res.saturation_time)
    res.saturation_time_max = std::max(res.saturation_time_max, st);

  res.values.resize(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(res.names.size()));
  for (size_t k = 0; k < rows.size(); ++k) res.values.row(static_cast<Eigen::Index>(k)) = rows[k];
  // Radial displacement (rotor minus stator) per bearing: its axes x and y.
  for (size_t b = 0; b < def.bearings.size(); ++b) {
    const auto& dx = disp[2 * b];
    const auto& dy = disp[2 * b + 1];
    double peak = 0.0;
    for (size_t k = 0; k < dx.size(); ++k) peak = std::max(peak, std::hypot(dx[k], dy[k]));
    res.bearings.push_back(def.bearings[b].name);
    res.radial_peak.push_back(peak);
    res.radial_final.push_back(std::hypot(dx.back(), dy.back()));
    res.displacement_peak = std::max(res.displacement_peak, peak);
    res.displacement_final = std::max(res.displacement_final, res.radial_final.back());
  }
  // Settling: the first sample after which every bearing displacement stays
  // within settling_band of its own peak around its final value.
  res.settling_defined = !o.periodic() && !halt;
  if (res.settling_defined) {
    double settle = 0.0;
    for (int j = 0; j < na; ++j) {
      double peak = 0.0;
      for (double v : disp[j]) peak = std::max(peak, std::abs(v));
      if (!(peak > 0)) continue;
      const double band = o.settling_band * peak, final = disp[j].back();
      for (size_t k = disp[j].size(); k-- > 0;)
        if (std::abs(disp[j][k] - final) > band) {
          settle = std::max(settle, res.time[std::min(k + 1, res.time.size() - 1)]);
          break;
        }
    }
    res.settling_time = settle;
  }
  res.notes.push_back(fmt::format(
      "the closed loop of the analysed model: {} structural modes of the closed-loop basis, {} "
      "states",
      m, n));
  if (o.sampled)
    res.notes.push_back(fmt::format(
        "digital controllers sampled in time at {:.6g} Hz ({} samples): discrete (Tustin) "
        "controllers updated at the samples, each command held from its sample plus the "
        "computation and amplifier delay",
        res.sample_rate_hz, res.samples_taken));
  else if (IsSampledData(def.controllers))
    res.notes.push_back(
        "digital controllers as their continuous delay model (Pade approximant of the "
        "sample-and-hold and computation delay), not sampled in time (digital: sampled)");
  res.notes.push_back(
      fmt::format("{}; states start at the centred, levitated bias point; gravity not applied",
                  o.profile.constant() ? "constant speed"
                                       : "speed profile (no drag torque: the speed is imposed)"));
  if (!res.switches.empty())
    res.notes.push_back(fmt::format(
        "{} notch schedule switch(es) crossed: controller states carried over, a notch switched "
        "on starting at its equilibrium for its input at that instant",
        res.switches.size()));
  if (!clip) res.notes.push_back("no coil-voltage saturation (saturation.voltage is off)");
  if (!limit)
    res.notes.push_back("no amplifier current limit (saturation.current is off)");
  else
    res.notes.push_back(
        "the current limit clamps the controller command before the amplifier's delay");
  if (nc == 0) res.notes.push_back("no catcher bearings (catcher block absent)");
  res.notes.push_back(
      nonlinear ? "the actuators' nonlinear force k (i0 +- i)^2 / (ge -+ x cos a)^2 and flux "
                  "linkage (the bias current held by its loop; the coil currents' lower limit "
                  "at zero not modelled)"
                : "the actuators' force linearised at the bias point (Ki i + Ks x; "
                  "actuator: nonlinear for the magnets' force law)");
  return out;
}

void TimeSimulationModule::Write(const AnalysisOutput& output, const std::string& dir,
                                 nlohmann::json* summary) const {
  const auto& r = static_cast<const TimeSimulationOutput&>(output);
  std::string csv = "time_s";
  std::vector<double> scale;
  for (size_t k = 0; k < r.names.size(); ++k) {
    const bool metres = r.units[k] == "m";
    scale.push_back(metres ? 1e6 : 1.0);
    csv += "," + r.names[k] + "_" + (metres ? std::string("um") : r.units[k]);
  }
  csv += "\n";
  for (size_t i = 0; i < r.time.size(); ++i) {
    csv += fmt::format("{:.10g}", r.time[i]);
    for (size_t k = 0; k < r.names.size(); ++k)
      csv += fmt::format(",{:.10g}", scale[k] * r.values(static_cast<Eigen::Index>(i),
                                                         static_cast<Eigen::Index>(k)));
    csv += "\n";
  }
  WriteFileAtomically((std::filesystem::path(dir) / "timeseries.csv").string(), csv);
  nlohmann::json j;
  j["speed_rpm"] = RadPerSecToRpm(r.speed);
  if (!r.profile.constant()) {
    std::vector<double> rpm;
    for (double v : r.profile.speeds) rpm.push_back(RadPerSecToRpm(v));
    j["speed_profile"] = {{"time_s", r.profile.times}, {"speed_rpm", rpm}};
  }
  j["duration_s"] = r.duration;
  if (r.sample_rate_hz > 0)
    j["digital"] = {
        {"mode", "sampled"}, {"sample_rate_hz", r.sample_rate_hz}, {"samples", r.samples_taken}};
  if (!r.pole_contact_axis.empty())
    j["pole_contact"] = {{"axis", r.pole_contact_axis}, {"time_s", r.pole_contact_time}};
  j["samples"] = r.time.size();
  j["relative_tolerance"] = r.relative_tolerance;
  j["reduced_states"] = r.reduced_states;
  if (!r.switches.empty()) {
    nlohmann::json sw = nlohmann::json::array();
    for (const auto& w : r.switches)
      sw.push_back({{"time_s", w.time},
                    {"speed_rpm", RadPerSecToRpm(w.speed)},
                    {"states_before", w.states_before},
                    {"states_after", w.states_after},
                    {"switched", w.what}});
    j["notch_switches"] = sw;
  }
  j["structural_modes"] = r.structural_modes;
  j["integrator"] = {{"method", "CVODE BDF, dense Newton"},
                     {"steps", r.stats.steps},
                     {"rhs_evaluations", r.stats.rhs_evaluations},
                     {"jacobian_evaluations", r.stats.jacobian_evaluations},
                     {"error_test_failures", r.stats.error_test_failures},
                     {"restarts", r.stats.restarts}};
  nlohmann::json bearings = nlohmann::json::array();
  for (size_t b = 0; b < r.bearings.size(); ++b)
    bearings.push_back({{"bearing", r.bearings[b]},
                        {"displacement_peak_um", 1e6 * r.radial_peak[b]},
                        {"displacement_final_um", 1e6 * r.radial_final[b]}});
  j["bearings"] = bearings;
  j["displacement_peak_um"] = 1e6 * r.displacement_peak;
  j["displacement_final_um"] = 1e6 * r.displacement_final;
  j["voltage_peak_V"] = r.voltage_peak;
  j["current_peak_A"] = r.current_peak;
  j["settling_time_s"] = r.settling_defined ? nlohmann::json(r.settling_time) : nlohmann::json();
  if (r.saturation_modelled) {
    nlohmann::json sat = nlohmann::json::object();
    for (size_t k = 0; k < r.axes.size(); ++k) sat[r.axes[k]] = r.saturation_time[k];
    j["saturation"] = {
        {"time_s", sat}, {"time_max_s", r.saturation_time_max}, {"events", r.saturation_events}};
  }
  if (r.current_limit_modelled) {
    nlohmann::json lim = nlohmann::json::object();
    for (size_t k = 0; k < r.axes.size(); ++k) lim[r.axes[k]] = r.current_limit_time[k];
    j["current_limit"] = {{"time_s", lim},
                          {"time_max_s", r.current_limit_time_max},
                          {"events", r.current_limit_events}};
  }
  if (r.catchers_modelled) {
    nlohmann::json cs = nlohmann::json::array();
    for (const auto& c : r.catchers)
      cs.push_back({{"bearing", c.bearing},
                    {"clearance_um", 1e6 * c.clearance},
                    {"touchdowns", c.touchdowns},
                    {"separations", c.separations},
                    {"first_touchdown_s",
                     c.first_touchdown >= 0 ? nlohmann::json(c.first_touchdown) : nlohmann::json()},
                    {"contact_time_s", c.contact_time},
                    {"force_peak_N", c.force_peak},
                    {"penetration_peak_um", 1e6 * c.penetration_peak}});
    j["catchers"] = cs;
    j["contact_count"] = r.contact_count;
    j["contact_force_peak_N"] = r.contact_force_peak;
  }
  if (r.initial_imag > 0)
    j["initial_mode"] = {{"real_per_s", r.initial_real},
                         {"imag_rad_per_s", r.initial_imag},
                         {"freq_hz", r.initial_imag / (2 * kPi)}};
  j["notes"] = r.notes;
  std::vector<std::string> columns = {"time_s"};
  for (size_t k = 0; k < r.names.size(); ++k)
    columns.push_back(r.names[k] + "_" + (r.units[k] == "m" ? std::string("um") : r.units[k]));
  j["columns"] = columns;
  (*summary)["time_simulation"] = j;
}

std::vector<ReportSection> TimeSimulationModule::Report(const ReportContext& context,
                                                        nlohmann::json* data) const {
  if (!context.Has("timeseries.csv")) return {};
  const nlohmann::json& s = context.summary();
  // The table's columns (summary.json records them); at most 4000 samples
  // drawn (every k-th row; timeseries.csv has them all).
  std::vector<std::string> cols;
  if (s.contains("time_simulation") && s["time_simulation"].contains("columns"))
    cols = s["time_simulation"]["columns"].get<std::vector<std::string>>();
  nlohmann::json all = context.Columns("timeseries.csv", cols);
  const size_t rows = all.contains("time_s") ? all["time_s"].size() : 0;
  const size_t every = rows > 4000 ? (rows + 3999) / 4000 : 1;
  if (every > 1)
    for (auto& [key, col] : all.items()) {
      nlohmann::json thin = nlohmann::json::array();
      for (size_t k = 0; k < col.size(); k += every) thin.push_back(col[k]);
      col = thin;
    }
  (*data)["timeseries"] = all;
  std::string h = "<p class=\"note\">The closed loop integrated in time (timeseries.csv; CVODE BDF";
  if (s.contains("time_simulation")) {
    const auto& t = s["time_simulation"];
    h += fmt::format(", relative tolerance {:.3g}, {} steps) at {:.0f} rpm",
                     t.value("relative_tolerance", 0.0),
                     t.contains("integrator") ? t["integrator"].value("steps", 0L) : 0L,
                     t.value("speed_rpm", 0.0));
    if (t.contains("saturation"))
      h += fmt::format("; amplifier voltage saturated for {:.4g} ms at most ({} entries)",
                       1e3 * t["saturation"].value("time_max_s", 0.0),
                       t["saturation"].value("events", 0));
    if (t.contains("catchers"))
      for (const auto& c : t["catchers"])
        h += fmt::format(
            "; catcher {}: {} touchdown(s), {} rebound(s), peak contact force "
            "{:.4g} N",
            HtmlEscape(c.value("bearing", std::string())), c.value("touchdowns", 0),
            c.value("separations", 0), c.value("force_peak_N", 0.0));
    h += ". ";
    if (t.contains("notes"))
      for (const auto& n : t["notes"]) h += HtmlEscape(n.get<std::string>()) + "; ";
  }
  h += "</p>\n";
  h += context.Plot("plot-time-traces", true) + context.Plot("plot-time-orbit");
  return {{"sec-time-simulation", "Time simulation", h}};
}

const AnalysisModule& TimeSimulationAnalysis() {
  static const TimeSimulationModule module;
  return module;
}

}  // namespace ambsynth
