// The time_simulation analysis module (src/analyses/time_simulation/; the
// study block, the model simulated and the outputs are described there): its
// option and result types, and the time functions its inputs are made of.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <string>
#include <vector>

#include "ambsynth/analysis/time_integration.h"
#include "ambsynth/study/analysis_module.h"

namespace ambsynth {

/// A scalar signal of time: a step, a ramp, a sine or a table (linear
/// between its points). Values in SI of the signal it drives.
struct TimeFunction {
  enum class Kind { kStep, kRamp, kSine, kTable };
  Kind kind = Kind::kStep;
  double value = 0.0;      ///< step height, ramp end value, sine amplitude
  double start = 0.0;      ///< s: step time, ramp start, sine start
  double end = 0.0;        ///< s: ramp end
  double frequency = 0.0;  ///< rad/s (sine)
  double phase = 0.0;      ///< rad (sine): value sin(frequency (t - start) + phase) from start
  std::vector<double> times, values;  ///< table: ascending times; held outside
  double Value(double t) const;
  /// Times where the function or its slope jumps (the integrator stops there).
  std::vector<double> Breakpoints() const;
  bool periodic() const { return kind == Kind::kSine; }
};

/// One input of the loop driven by a time function: a named closed-loop input
/// (system/closed_loop.h: force.n<N>.x|y, runout.<b>.<axis>, inject.<b>.<axis>)
/// or the ground's acceleration acceleration.x|y (m/s^2).
struct TimeInput {
  std::string signal;
  TimeFunction function;
};

/// The catcher (backup) bearings of every magnetic bearing: linear contact
/// stiffness and damping beyond the radial clearance, Coulomb friction.
struct CatcherOptions {
  bool enabled = false;
  double stiffness = 0.0;       ///< N/m
  double damping = 0.0;         ///< N s/m
  double friction = 0.0;        ///< Coulomb coefficient
  double journal_radius = 0.0;  ///< m: the spinning surface's slip speed Omega R
  bool inner_surface = false;   ///< an inside-out rotor's bore on an inner catcher
  double clearance = 0.0;       ///< m; 0: each bearing's catcher_clearance
};

/// The spin speed against time: piecewise linear through (times, speeds),
/// held outside; one point is a constant speed.
struct SpeedProfile {
  std::vector<double> times = {0.0}, speeds = {0.0};  ///< s, rad/s
  bool constant() const { return speeds.size() == 1; }
  double At(double t) const;
  /// The rotor's angle turned since t = 0 (rad), the integral of At.
  double Angle(double t) const;
  double Max() const;
  double Min() const;
};

struct TimeSimulationOptions : AnalysisOptions {
  double speed = 0.0;  ///< rad/s: the constant speed (profile.constant())
  SpeedProfile profile;
  double speed_step = 0.0;   ///< rad/s, grid of the loop's matrices over a profile
  double duration = 0.0;     ///< s
  double output_step = 0.0;  ///< s
  double relative_tolerance = 1e-6;
  double displacement_tolerance = 1e-10;  ///< m, absolute, mapped onto the modal states
  double state_tolerance = 1e-9;          ///< absolute, coil/sensor/controller states (SI)
  int max_order = 5;                      ///< BDF order limit
  std::vector<TimeInput> inputs;
  bool imbalance = false;  ///< the study's disturbances.imbalance at `speed`
  bool runout = false;     ///< the study's disturbances.runout at `speed`
  bool voltage_saturation = false;
  bool current_saturation = false;  ///< the amplifier's max_current
  bool nonlinear_actuator = false;  ///< the actuators' force law instead of Ki i + Ks x
  /// Digital controllers sampled in time (digital: sampled): the discrete
  /// controllers updated at the samples, their commands held; otherwise
  /// their continuous delay model.
  bool sampled = false;
  CatcherOptions catcher;
  std::vector<std::string> outputs;  ///< closed-loop output names
  double settling_band = 0.05;       ///< fraction of each displacement's peak
  /// Start in a closed-loop mode instead of at rest: the real part of the
  /// eigenvector of the analysed loop (at the start speed) whose damped
  /// frequency is nearest `initial_mode_hz`, scaled so that its largest
  /// translation anywhere on the model is `initial_amplitude` (a free
  /// decay). 0: at rest.
  double initial_mode_hz = 0.0;
  double initial_amplitude = 1e-6;             ///< m
  std::vector<int> force_nodes, output_nodes;  ///< 0-based, for signals named by node
  /// Whether any input repeats (a sine, imbalance, runout): no settling time then.
  bool periodic() const;
};

struct TimeSimulationOutput : AnalysisOutput {
  std::vector<double> time;        ///< s
  std::vector<std::string> names;  ///< output signal names
  std::vector<std::string> units;  ///< their units
  Eigen::MatrixXd values;          ///< samples x outputs, SI
  /// Per bearing: radial displacement rotor minus stator (m), peak and at the end.
  std::vector<std::string> bearings;
  std::vector<double> radial_peak, radial_final;
  double displacement_peak = 0.0, displacement_final = 0.0;  ///< m, over the bearings
  bool settling_defined = false;  ///< no periodic input: the settling time applies
  double settling_time = std::numeric_limits<double>::quiet_NaN();  ///< s
  double voltage_peak = 0.0;  ///< V, |coil voltage| over the axes
  double current_peak = 0.0;  ///< A, bias + |control current| over the axes
  /// Per bearing axis: time with the amplifier's voltage at its limit (s).
  std::vector<std::string> axes;
  bool saturation_modelled = false;
  std::vector<double> saturation_time;
  double saturation_time_max = 0.0;
  int saturation_events = 0;  ///< entries into saturation, over the axes
  /// Per catcher bearing: touchdowns (entries into contact, located as
  /// roots), separations (rebounds), time in contact, peak normal force and
  /// penetration (over the output samples).
  struct CatcherResult {
    std::string bearing;
    double clearance = 0.0;
    int touchdowns = 0, separations = 0;
    double first_touchdown = -1.0, contact_time = 0.0, force_peak = 0.0, penetration_peak = 0.0;
  };
  /// Per bearing axis: time with the current reference at the amplifier's
  /// limit (s), with saturation.current.
  bool current_limit_modelled = false;
  std::vector<double> current_limit_time;
  std::vector<double> current_limit_first;  ///< s, first entry per axis; -1: never
  double current_limit_time_max = 0.0;
  int current_limit_events = 0;
  bool catchers_modelled = false;
  std::vector<CatcherResult> catchers;
  int contact_count = 0;
  double contact_force_peak = 0.0, penetration_peak = 0.0;  ///< N, m (over the catchers)
  /// Notch schedule switches crossed by the speed profile: the time, speed,
  /// the loop's state count either side and what switched ("on: 6X, 11X").
  struct Switch {
    double time = 0.0, speed = 0.0;  ///< s, rad/s
    int states_before = 0, states_after = 0;
    std::string what;
  };
  std::vector<Switch> switches;
  /// With actuator: nonlinear, a rotor pulled onto a pole: the axis and
  /// the located time it closed 90 % of the effective gap (the run stops at
  /// the next output sample). Empty axis: none.
  std::string pole_contact_axis;
  double pole_contact_time = 0.0;
  /// With digital: sampled, the sample rate (Hz) and the samples taken.
  double sample_rate_hz = 0.0;
  long samples_taken = 0;
  TimeIntegrationStats stats;
  int reduced_states = 0, structural_modes = 0;  ///< reduced_states: at t = 0
  /// With `initial.mode`: the eigenvalue the run starts in (1/s, rad/s).
  double initial_real = 0.0, initial_imag = 0.0;
  double speed = 0.0, duration = 0.0, relative_tolerance = 0.0;  ///< speed: at t = 0
  SpeedProfile profile;
  std::vector<std::string> notes;  ///< what the model leaves out (summary.json)
};

/// The module's descriptor (registered in src/analyses/registry.cc).
const AnalysisModule& TimeSimulationAnalysis();

}  // namespace ambsynth
