#include "ambsynth/system/closed_loop.h"

#include <fmt/format.h>

#include <Eigen/SparseLU>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ambsynth/control/blocks.h"
#include "ambsynth/control/digital.h"

namespace ambsynth {

namespace {

using cd = std::complex<double>;
using Triplets = std::vector<Eigen::Triplet<double>>;

const char* kAxis[2] = {"x", "y"};

// A vector over the free DOFs: +dir at node `plus`, -dir at node `minus`
// (either may be -1: ground). Fixed DOFs drop out.
Eigen::VectorXd NodeDirection(const ClosedLoopDefinition& def, int plus, int minus, double angle) {
  Eigen::VectorXd t = Eigen::VectorXd::Zero(def.M.rows());
  const double dx = std::cos(angle), dy = std::sin(angle);
  auto add = [&](int node, double sign) {
    if (node < 0) return;
    const int ix = def.free_index.at(4 * node), iy = def.free_index.at(4 * node + 1);
    if (ix >= 0) t(ix) += sign * dx;
    if (iy >= 0) t(iy) += sign * dy;
  };
  add(plus, 1.0);
  add(minus, -1.0);
  return t;
}

// The actuator constants of a bearing's axes (both axes alike): the one
// place the closed loop and the port split (ActuatorModel) take them from.
struct ActuatorConstants {
  double Ki, Ks, R, L, Kpa, Kia, ga, Kb, we;
};
ActuatorConstants ActuatorConstantsOf(const BearingSpec& bs) {
  const Actuator act(bs.actuator);
  const Amplifier amp(bs.amplifier, act.Resistance(), act.Inductance());
  ActuatorConstants c;
  c.Ki = act.Ki();
  c.Ks = act.Ks();
  c.R = act.Resistance();
  c.L = act.Inductance();
  c.Kpa = amp.LoopGain();
  c.Kia = c.Kpa * c.R / c.L;
  c.ga = amp.gain();
  c.Kb = act.BackEmfCoefficient();
  c.we = bs.actuator.eddy_current_corner;
  return c;
}

}  // namespace

std::vector<SignalInfo> ClosedLoopInputs(const std::vector<BearingSpec>& bearings,
                                         const std::vector<int>& force_nodes, ControllerForm form) {
  namespace sn = signal_name;
  std::vector<SignalInfo> v;
  for (const auto& b : bearings)
    for (int a = 0; a < 2; ++a)
      v.push_back({sn::Runout(b.name, a), "m", sn::Axis(b.name, a) + ".sensor"});
  for (const auto& b : bearings)
    for (int a = 0; a < 2; ++a)
      v.push_back({sn::Inject(b.name, a), "V", sn::Axis(b.name, a) + ".controller"});
  for (int n : force_nodes)
    for (int a = 0; a < 2; ++a) v.push_back({sn::Force(n, a), "N", "structure"});
  if (form != ControllerForm::kStates)
    for (const auto& b : bearings)
      for (int a = 0; a < 2; ++a)
        v.push_back({sn::CommandIn(b.name, a), "V", sn::Axis(b.name, a) + ".controller"});
  return v;
}

std::vector<SignalInfo> ClosedLoopOutputs(const std::vector<BearingSpec>& bearings,
                                          const std::vector<int>& output_nodes) {
  namespace sn = signal_name;
  struct Kind {
    std::string (*name)(const std::string&, int);
    const char* unit;
    const char* block;  // "" = structure
  };
  const Kind kinds[] = {{sn::Disp, "m", ""},           {sn::CtrlIn, "V", "controller"},
                        {sn::Sensor, "V", "sensor"},   {sn::Current, "A", "current"},
                        {sn::Voltage, "V", "current"}, {sn::Command, "V", "controller"}};
  std::vector<SignalInfo> v;
  for (const Kind& k : kinds)
    for (const auto& b : bearings)
      for (int a = 0; a < 2; ++a)
        v.push_back(
            {k.name(b.name, a), k.unit,
             std::string(k.block).empty() ? "structure" : sn::Axis(b.name, a) + "." + k.block});
  for (int n : output_nodes)
    for (int a = 0; a < 2; ++a) v.push_back({sn::Node(n, a), "m", "structure"});
  return v;
}

void DefaultSignalNodes(const std::vector<BearingSpec>& bearings, std::vector<int>* force_nodes,
                        std::vector<int>* output_nodes) {
  auto add = [](std::vector<int>* v, int n) {
    if (n >= 0 && std::find(v->begin(), v->end(), n) == v->end()) v->push_back(n);
  };
  for (const auto& b : bearings) {
    add(force_nodes, b.rotor_node);
    add(output_nodes, b.rotor_node);
    add(output_nodes, b.stator_node);
  }
}

namespace signal_name {
std::string Axis(const std::string& bearing, int axis) { return bearing + "." + kAxis[axis]; }
std::string Runout(const std::string& bearing, int axis) { return "runout." + Axis(bearing, axis); }
std::string Inject(const std::string& bearing, int axis) { return "inject." + Axis(bearing, axis); }
std::string Force(int node, int axis) { return fmt::format("force.n{}.{}", node + 1, kAxis[axis]); }
std::string CommandIn(const std::string& bearing, int axis) {
  return "command_in." + Axis(bearing, axis);
}
std::string Disp(const std::string& bearing, int axis) { return "disp." + Axis(bearing, axis); }
std::string CtrlIn(const std::string& bearing, int axis) {
  return "ctrl_in." + Axis(bearing, axis);
}
std::string Sensor(const std::string& bearing, int axis) { return "sensor." + Axis(bearing, axis); }
std::string Current(const std::string& bearing, int axis) {
  return "current." + Axis(bearing, axis);
}
std::string Voltage(const std::string& bearing, int axis) {
  return "voltage." + Axis(bearing, axis);
}
std::string Command(const std::string& bearing, int axis) {
  return "command." + Axis(bearing, axis);
}
std::string Node(int node, int axis) { return fmt::format("node{}.{}", node + 1, kAxis[axis]); }
}  // namespace signal_name

int SignalNode(const std::string& name, const std::string& prefix, int nodes) {
  if (name.rfind(prefix, 0) != 0) return -1;
  const size_t dot = name.find('.', prefix.size());
  if (dot == std::string::npos || dot == prefix.size() || dot - prefix.size() > 6) return -1;
  const std::string digits = name.substr(prefix.size(), dot - prefix.size());
  if (digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  const std::string axis = name.substr(dot + 1);
  if (axis != "x" && axis != "y") return -1;
  const int n = std::stoi(digits);
  return n >= 1 && n <= nodes ? n - 1 : -1;
}

int SignalIndex(const std::vector<SignalInfo>& list, const std::string& name) {
  const int i = FindSignal(list, name);
  if (i < 0) throw std::logic_error("closed loop: no signal named " + name);
  return i;
}

int FindSignal(const std::vector<SignalInfo>& list, const std::string& name) {
  for (size_t i = 0; i < list.size(); ++i)
    if (list[i].name == name) return static_cast<int>(i);
  return -1;
}

ControllerSpec DelayModelController(const ControllerSpec& spec) {
  if (!spec.digital.enabled()) return spec;
  ControllerSpec c = spec;
  c.digital = DigitalSpec{};
  c.delay = 0.5 * spec.digital.SamplePeriod() + spec.digital.computation_delay;
  c.delay_order = kDelayModelPadeOrder;
  return c;
}

std::complex<double> AxisControllerResponse(const ControllerSpec& spec,
                                            const AmplifierSpec& amplifier, double omega,
                                            double w) {
  const cd jw(0.0, w);
  cd k;
  if (spec.digital.enabled()) {
    const double T = spec.digital.SamplePeriod();
    k = DiscreteControllerTf(spec, omega, std::exp(jw * T)) * SampledDataFactor(spec.digital, w);
  } else {
    k = ControllerTf(spec, omega, jw);
  }
  if (amplifier.delay > 0) k *= std::exp(-jw * amplifier.delay);
  return k;
}

std::vector<std::complex<double>> AxisControllerResponses(const ControllerSpec& spec,
                                                          const AmplifierSpec& amplifier,
                                                          double omega,
                                                          const std::vector<double>& w) {
  if (!spec.digital.enabled()) {
    std::vector<cd> out;
    for (double x : w) out.push_back(AxisControllerResponse(spec, amplifier, omega, x));
    return out;
  }
  const double T = spec.digital.SamplePeriod();
  std::vector<cd> z;
  for (double x : w) z.push_back(std::exp(cd(0.0, x) * T));
  std::vector<cd> k = DiscreteControllerTf(spec, omega, z);
  for (size_t i = 0; i < w.size(); ++i) {
    k[i] *= SampledDataFactor(spec.digital, w[i]);
    if (amplifier.delay > 0) k[i] *= std::exp(-cd(0.0, w[i]) * amplifier.delay);
  }
  return k;
}

ClosedLoopBlocks AssembleClosedLoop(const ClosedLoopDefinition& def, double omega,
                                    ControllerForm form) {
  const int nq = static_cast<int>(def.M.rows());
  const int nb = static_cast<int>(def.bearings.size());
  const int naxes = 2 * nb;
  const bool open = form != ControllerForm::kStates;  // no controller states, command inputs
  if (static_cast<int>(def.controllers.size()) != naxes)
    throw std::invalid_argument("controllers: one per bearing axis is required");
  ClosedLoopBlocks b;
  b.omega = omega;
  b.M = def.M;
  b.D = def.C + omega * def.G;

  // Per-axis geometry and component models.
  struct AxisData {
    std::string bearing;   // the bearing's name
    int axis = 0;          // 0 x, 1 y
    std::string prefix;    // signal_name::Axis(bearing, axis)
    Eigen::VectorXd t, s;  // actuator and sensor directions over free DOFs
    double Ki, Ks, R, L, Kpa, Kia, ga, Kb, Gs, ws, we;
    StateSpace aaf, ctrl, amp_delay;  // anti-alias, controller (none when open), amplifier delay
    // State offsets in w: current loop, eddy lag, sensor, anti-alias, controller, delay.
    int ic = -1, z = -1, ie = -1, ys = -1, xa = -1, xc = -1, xd = -1;
  };
  std::vector<AxisData> ax(naxes);
  int nw = 0;
  for (int bi = 0; bi < nb; ++bi) {
    const BearingSpec& bs = def.bearings[bi];
    const ActuatorConstants k = ActuatorConstantsOf(bs);
    for (int a = 0; a < 2; ++a) {
      AxisData& d = ax[2 * bi + a];
      d.bearing = bs.name;
      d.axis = a;
      d.prefix = signal_name::Axis(bs.name, a);
      const double axis_angle = bs.frame_angle + (a == 0 ? 0.0 : 0.5 * 3.14159265358979323846);
      d.t = NodeDirection(def, bs.rotor_node, bs.stator_node, axis_angle);
      const SensorSpec& sn = a == 0 ? bs.sensor_x : bs.sensor_y;
      const int meas = sn.node >= 0 ? sn.node : bs.rotor_node;
      const int ref = sn.reference_node == -2
                          ? -1
                          : (sn.reference_node >= 0 ? sn.reference_node : bs.stator_node);
      d.s = NodeDirection(def, meas, ref, bs.frame_angle + sn.angle);
      d.Ki = k.Ki;
      d.Ks = k.Ks;
      d.R = k.R;
      d.L = k.L;
      d.Kpa = k.Kpa;
      d.Kia = k.Kia;
      d.ga = k.ga;
      d.Kb = k.Kb;
      d.Gs = sn.gain;
      d.ws = 2.0 * 3.14159265358979323846 * sn.bandwidth_hz;
      d.we = k.we;
      const ControllerSpec& spec = def.controllers[2 * bi + a];
      d.aaf = AntiAliasFilter(spec.digital);
      d.ctrl = open ? StaticGain(0.0) : RealizeController(DelayModelController(spec), omega);
      d.amp_delay = form == ControllerForm::kOpen
                        ? StaticGain(1.0)
                        : PadeDelay(bs.amplifier.delay, bs.amplifier.delay_order);
      d.ic = nw++;
      d.z = nw++;
      if (d.we > 0) d.ie = nw++;
      if (d.ws > 0) d.ys = nw++;
      d.xa = nw;
      nw += d.aaf.states();
      d.xc = nw;
      nw += d.ctrl.states();
      d.xd = nw;
      nw += d.amp_delay.states();
    }
  }

  // Signals.
  b.w_states.resize(nw);
  for (const AxisData& d : ax) {
    b.w_states[d.ic] = {d.prefix + ".ic", "A", d.prefix + ".current"};
    b.w_states[d.z] = {d.prefix + ".current_loop_integral", "A*s", d.prefix + ".current"};
    if (d.ie >= 0) b.w_states[d.ie] = {d.prefix + ".eddy_current", "A", d.prefix + ".current"};
    if (d.ys >= 0) b.w_states[d.ys] = {d.prefix + ".sensor", "V", d.prefix + ".sensor"};
    for (int k = 0; k < d.aaf.states(); ++k)
      b.w_states[d.xa + k] = {fmt::format("{}.anti_alias.{}", d.prefix, k), "V",
                              d.prefix + ".anti_alias"};
    for (int k = 0; k < d.ctrl.states(); ++k)
      b.w_states[d.xc + k] = {fmt::format("{}.controller.{}", d.prefix, k), "V",
                              d.prefix + ".controller"};
    for (int k = 0; k < d.amp_delay.states(); ++k)
      b.w_states[d.xd + k] = {fmt::format("{}.amplifier_delay.{}", d.prefix, k), "V",
                              d.prefix + ".amplifier"};
  }
  b.inputs = ClosedLoopInputs(def.bearings, def.force_nodes, form);
  const int nu = static_cast<int>(b.inputs.size());
  const int in_runout = 0, in_inject = naxes, in_force = 2 * naxes;
  const int in_command = in_force + 2 * static_cast<int>(def.force_nodes.size());

  // Structure blocks.
  SparseMatrixD Kneg(nq, nq);
  {
    Triplets tr;
    for (const AxisData& d : ax)
      for (int i = 0; i < nq; ++i)
        if (d.t(i) != 0)
          for (int k = 0; k < nq; ++k)
            if (d.t(k) != 0) tr.emplace_back(i, k, -d.Ks * d.t(i) * d.t(k));
    Kneg.setFromTriplets(tr.begin(), tr.end());
  }
  b.Kp = def.K + Kneg;
  if (def.Kc.size() > 0) b.Kp += omega * def.Kc;  // K(Omega) = K + Omega Kc
  {
    Triplets tw, tu;
    for (const AxisData& d : ax)
      for (int i = 0; i < nq; ++i)
        if (d.t(i) != 0) tw.emplace_back(i, d.ie >= 0 ? d.ie : d.ic, d.Ki * d.t(i));
    b.Fw.resize(nq, nw);
    b.Fw.setFromTriplets(tw.begin(), tw.end());
    for (size_t fi = 0; fi < def.force_nodes.size(); ++fi)
      for (int a = 0; a < 2; ++a) {
        const int dof = def.free_index.at(4 * def.force_nodes[fi] + a);
        if (dof >= 0) tu.emplace_back(dof, in_force + 2 * static_cast<int>(fi) + a, 1.0);
      }
    b.Fu.resize(nq, nu);
    b.Fu.setFromTriplets(tu.begin(), tu.end());
  }

  // w-state equations. Sensor output y_j and controller input e_j as linear
  // forms over (q, w, u); controller output u_j likewise.
  b.Aw = Eigen::MatrixXd::Zero(nw, nw);
  b.Awq = Eigen::MatrixXd::Zero(nw, nq);
  b.Awv = Eigen::MatrixXd::Zero(nw, nq);
  b.Bw = Eigen::MatrixXd::Zero(nw, nu);
  struct Form {
    Eigen::RowVectorXd q, w, u;
  };
  auto zero_form = [&]() {
    return Form{Eigen::RowVectorXd::Zero(nq), Eigen::RowVectorXd::Zero(nw),
                Eigen::RowVectorXd::Zero(nu)};
  };
  std::vector<Form> ua_forms;  // amplifier current-loop reference per axis
  // A SISO block x' = A x + B in, out = C x + D in with states at x0 of w.
  const auto apply = [&](const StateSpace& g, int x0, const Form& in) {
    const int m = g.states();
    if (m > 0) b.Aw.block(x0, x0, m, m) += g.A;
    for (int k = 0; k < m; ++k) {
      b.Awq.row(x0 + k) += g.B(k, 0) * in.q;
      b.Aw.row(x0 + k) += g.B(k, 0) * in.w;
      b.Bw.row(x0 + k) += g.B(k, 0) * in.u;
    }
    Form out{g.D(0, 0) * in.q, g.D(0, 0) * in.w, g.D(0, 0) * in.u};
    for (int k = 0; k < m; ++k) out.w(x0 + k) += g.C(0, k);
    return out;
  };
  std::vector<Form> y(naxes, zero_form()), e(naxes, zero_form()), u(naxes, zero_form());
  for (int j = 0; j < naxes; ++j) {
    const AxisData& d = ax[j];
    if (d.ys >= 0) {
      b.Awq.row(d.ys) += d.ws * d.Gs * d.s.transpose();
      b.Bw(d.ys, in_runout + j) += d.ws * d.Gs;
      b.Aw(d.ys, d.ys) -= d.ws;
      y[j].w(d.ys) = 1.0;
    } else {
      y[j].q = d.Gs * d.s.transpose();
      y[j].u(in_runout + j) = d.Gs;
    }
    // The anti-alias filter belongs to the sensor path: the controller input is
    // its output plus the injection.
    e[j] = apply(d.aaf, d.xa, y[j]);
    e[j].u(in_inject + j) += 1.0;
    u[j] = apply(d.ctrl, d.xc, e[j]);
    if (open) u[j].u(in_command + j) += 1.0;
    // The amplifier's delay, then its current loop:
    //   L ic' = Kpa (ga ua - ic) + Kia z - R ic - Kb t^T q';  z' = ga ua - ic.
    const Form ua = apply(d.amp_delay, d.xd, u[j]);
    b.Awq.row(d.ic) += (d.Kpa * d.ga / d.L) * ua.q;
    b.Aw.row(d.ic) += (d.Kpa * d.ga / d.L) * ua.w;
    b.Bw.row(d.ic) += (d.Kpa * d.ga / d.L) * ua.u;
    b.Aw(d.ic, d.ic) -= (d.Kpa + d.R) / d.L;
    b.Aw(d.ic, d.z) += d.Kia / d.L;
    b.Awv.row(d.ic) -= (d.Kb / d.L) * d.t.transpose();
    b.Awq.row(d.z) += d.ga * ua.q;
    b.Aw.row(d.z) += d.ga * ua.w;
    b.Bw.row(d.z) += d.ga * ua.u;
    b.Aw(d.z, d.ic) -= 1.0;
    // Eddy-current lag of the force: ie' = we (ic - ie).
    if (d.ie >= 0) {
      b.Aw(d.ie, d.ic) += d.we;
      b.Aw(d.ie, d.ie) -= d.we;
    }
    ua_forms.push_back(ua);
  }

  // Outputs.
  std::vector<Form> rows;
  auto add_out = [&](SignalInfo info, const Form& f) {
    b.outputs.push_back(std::move(info));
    rows.push_back(f);
  };
  std::vector<Eigen::RowVectorXd> vrows;
  for (int j = 0; j < naxes; ++j) {
    const AxisData& d = ax[j];
    Form f = zero_form();
    f.q = d.t.transpose();
    add_out({signal_name::Disp(d.bearing, d.axis), "m", "structure"}, f);
    vrows.push_back(Eigen::RowVectorXd::Zero(nq));
  }
  for (int j = 0; j < naxes; ++j) {
    add_out({signal_name::CtrlIn(ax[j].bearing, ax[j].axis), "V", ax[j].prefix + ".controller"},
            e[j]);
    vrows.push_back(Eigen::RowVectorXd::Zero(nq));
  }
  for (int j = 0; j < naxes; ++j) {
    add_out({signal_name::Sensor(ax[j].bearing, ax[j].axis), "V", ax[j].prefix + ".sensor"}, y[j]);
    vrows.push_back(Eigen::RowVectorXd::Zero(nq));
  }
  for (int j = 0; j < naxes; ++j) {
    Form f = zero_form();
    f.w(ax[j].ic) = 1.0;
    add_out({signal_name::Current(ax[j].bearing, ax[j].axis), "A", ax[j].prefix + ".current"}, f);
    vrows.push_back(Eigen::RowVectorXd::Zero(nq));
  }
  for (int j = 0; j < naxes; ++j) {
    const AxisData& d = ax[j];
    // v = Kpa (ga ua - ic) + Kia z
    Form f = zero_form();
    f.q = d.Kpa * d.ga * ua_forms[j].q;
    f.w = d.Kpa * d.ga * ua_forms[j].w;
    f.u = d.Kpa * d.ga * ua_forms[j].u;
    f.w(d.ic) -= d.Kpa;
    f.w(d.z) += d.Kia;
    add_out({signal_name::Voltage(d.bearing, d.axis), "V", d.prefix + ".current"}, f);
    vrows.push_back(Eigen::RowVectorXd::Zero(nq));
  }
  for (int j = 0; j < naxes; ++j) {
    add_out({signal_name::Command(ax[j].bearing, ax[j].axis), "V", ax[j].prefix + ".controller"},
            u[j]);
    vrows.push_back(Eigen::RowVectorXd::Zero(nq));
  }
  for (int n : def.output_nodes)
    for (int a = 0; a < 2; ++a) {
      Form f = zero_form();
      const int dof = def.free_index.at(4 * n + a);
      if (dof >= 0) f.q(dof) = 1.0;
      add_out({signal_name::Node(n, a), "m", "structure"}, f);
      vrows.push_back(Eigen::RowVectorXd::Zero(nq));
    }
  // The names are those the study layer validates against (ClosedLoopInputs/Outputs).
  {
    const auto in = ClosedLoopInputs(def.bearings, def.force_nodes, form);
    const auto out = ClosedLoopOutputs(def.bearings, def.output_nodes);
    bool same = in.size() == b.inputs.size() && out.size() == b.outputs.size();
    for (size_t i = 0; same && i < in.size(); ++i) same = in[i].name == b.inputs[i].name;
    for (size_t i = 0; same && i < out.size(); ++i) same = out[i].name == b.outputs[i].name;
    if (!same)
      throw std::logic_error("closed loop: signal names differ from ClosedLoopInputs/Outputs");
  }
  const int ny = static_cast<int>(rows.size());
  b.Cq.resize(ny, nq);
  b.Cv.resize(ny, nq);
  b.Cw.resize(ny, nw);
  b.Du.resize(ny, nu);
  for (int i = 0; i < ny; ++i) {
    b.Cq.row(i) = rows[i].q;
    b.Cv.row(i) = vrows[i];
    b.Cw.row(i) = rows[i].w;
    b.Du.row(i) = rows[i].u;
  }
  return b;
}

StateSpace ActuatorModel(const BearingSpec& bearing) {
  const ActuatorConstants k = ActuatorConstantsOf(bearing);
  const StateSpace d = PadeDelay(bearing.amplifier.delay, bearing.amplifier.delay_order);
  const int nd = d.states(), ic = nd, z = nd + 1, ie = k.we > 0 ? nd + 2 : -1;
  const int n = nd + (ie >= 0 ? 3 : 2);
  StateSpace g;
  g.A = Eigen::MatrixXd::Zero(n, n);
  g.B = Eigen::MatrixXd::Zero(n, 3);
  g.C = Eigen::MatrixXd::Zero(1, n);
  g.D = Eigen::MatrixXd::Zero(1, 3);
  // The delay: xd' = Ad xd + Bd u, ua = Cd xd + Dd u.
  g.A.topLeftCorner(nd, nd) = d.A;
  g.B.block(0, 0, nd, 1) = d.B;
  // L ic' = Kpa (ga ua - ic) + Kia z - R ic - Kb r';  z' = ga ua - ic.
  const double cu = k.Kpa * k.ga / k.L;
  g.A.block(ic, 0, 1, nd) = cu * d.C;
  g.B(ic, 0) = cu * d.D(0, 0);
  g.A(ic, ic) = -(k.Kpa + k.R) / k.L;
  g.A(ic, z) = k.Kia / k.L;
  g.B(ic, 2) = -k.Kb / k.L;
  g.A.block(z, 0, 1, nd) = k.ga * d.C;
  g.B(z, 0) = k.ga * d.D(0, 0);
  g.A(z, ic) = -1.0;
  if (ie >= 0) {  // ie' = we (ic - ie)
    g.A(ie, ic) = k.we;
    g.A(ie, ie) = -k.we;
  }
  // F = Ki ic (ie) + Ks r.
  g.C(0, ie >= 0 ? ie : ic) = k.Ki;
  g.D(0, 1) = k.Ks;
  return g;
}

ClosedLoopBlocks AssemblePortPlant(const ClosedLoopDefinition& def, double omega) {
  const ClosedLoopBlocks open = AssembleClosedLoop(def, omega, ControllerForm::kOpen);
  const int nq = open.nq(), na = 2 * static_cast<int>(def.bearings.size());
  // The w states kept: everything but the current loops (sensor, anti-alias).
  std::vector<int> keep, drop;
  for (int i = 0; i < open.nw(); ++i) {
    const std::string& blk = open.w_states[i].block;
    const bool coil = blk.size() >= 8 && blk.compare(blk.size() - 8, 8, ".current") == 0;
    (coil ? drop : keep).push_back(i);
  }
  const auto sub = [](const Eigen::MatrixXd& m, const std::vector<int>& r,
                      const std::vector<int>& c) {
    Eigen::MatrixXd out(r.size(), c.size());
    for (size_t i = 0; i < r.size(); ++i)
      for (size_t j = 0; j < c.size(); ++j) out(i, j) = m(r[i], c[j]);
    return out;
  };
  std::vector<int> all_q(nq);
  for (int i = 0; i < nq; ++i) all_q[i] = i;
  // The kept states must not see the current loops (they are the sensor path).
  if ((sub(open.Aw, keep, drop).array() != 0.0).any())
    throw std::logic_error("port plant: a sensor state depends on a current-loop state");
  ClosedLoopBlocks b;
  b.omega = omega;
  b.M = open.M;
  b.D = open.D;
  b.Kp = def.K;
  if (def.Kc.size() > 0) b.Kp += omega * def.Kc;
  b.Aw = sub(open.Aw, keep, keep);
  b.Awq = sub(open.Awq, keep, all_q);
  b.Awv = sub(open.Awv, keep, all_q);
  for (int i : keep) b.w_states.push_back(open.w_states[i]);
  const int nw = static_cast<int>(keep.size());
  b.Fw.resize(nq, nw);  // no force from the sensor path
  b.Bw = Eigen::MatrixXd::Zero(nw, na);
  // Inputs: the port forces F_j along t_j (the disp output's row).
  Triplets tu;
  std::vector<Eigen::RowVectorXd> t(na);
  for (int j = 0; j < na; ++j) {
    const std::string& name = def.bearings[j / 2].name;
    const int disp = SignalIndex(open.outputs, signal_name::Disp(name, j % 2));
    t[j] = open.Cq.row(disp);
    for (int i = 0; i < nq; ++i)
      if (t[j](i) != 0.0) tu.emplace_back(i, j, t[j](i));
    b.inputs.push_back({"port." + signal_name::Axis(name, j % 2), "N", "structure"});
  }
  b.Fu.resize(nq, na);
  b.Fu.setFromTriplets(tu.begin(), tu.end());
  // Outputs: e_j (ctrl_in), r_j, r_j'.
  b.Cq = Eigen::MatrixXd::Zero(3 * na, nq);
  b.Cv = Eigen::MatrixXd::Zero(3 * na, nq);
  b.Cw = Eigen::MatrixXd::Zero(3 * na, nw);
  b.Du = Eigen::MatrixXd::Zero(3 * na, na);
  for (int j = 0; j < na; ++j) {
    const std::string& name = def.bearings[j / 2].name;
    const int e = SignalIndex(open.outputs, signal_name::CtrlIn(name, j % 2));
    if ((sub(open.Cw, {e}, drop).array() != 0.0).any() || (open.Cv.row(e).array() != 0.0).any())
      throw std::logic_error("port plant: a controller input depends on a current-loop state");
    b.Cq.row(j) = open.Cq.row(e);
    b.Cw.row(j) = sub(open.Cw, {e}, keep);
    b.Cq.row(na + j) = t[j];
    b.Cv.row(2 * na + j) = t[j];
    b.outputs.push_back(open.outputs[e]);
  }
  for (int j = 0; j < na; ++j)
    b.outputs.push_back(open.outputs[SignalIndex(
        open.outputs, signal_name::Disp(def.bearings[j / 2].name, j % 2))]);
  for (int j = 0; j < na; ++j)
    b.outputs.push_back(
        {"disp_rate." + signal_name::Axis(def.bearings[j / 2].name, j % 2), "m/s", "structure"});
  return b;
}

StateSpace ClosedLoopStateSpace(const ClosedLoopDefinition& def, double omega,
                                const std::vector<std::string>& inputs,
                                const std::vector<std::string>& outputs) {
  const Descriptor d = ToDescriptor(AssembleClosedLoop(def, omega));
  const SparseStateSpace ss = ToStateSpace(d);
  const Eigen::MatrixXd B(ss.B), C(ss.C), D(ss.D);
  std::vector<int> in, out;
  for (const auto& n : inputs) in.push_back(SignalIndex(d.inputs, n));
  for (const auto& n : outputs) out.push_back(SignalIndex(d.outputs, n));
  StateSpace g;
  g.A = Eigen::MatrixXd(ss.A);
  g.B.resize(g.A.rows(), static_cast<long>(in.size()));
  g.C.resize(static_cast<long>(out.size()), g.A.cols());
  g.D.resize(static_cast<long>(out.size()), static_cast<long>(in.size()));
  for (size_t i = 0; i < in.size(); ++i) g.B.col(static_cast<long>(i)) = B.col(in[i]);
  for (size_t k = 0; k < out.size(); ++k) {
    g.C.row(static_cast<long>(k)) = C.row(out[k]);
    for (size_t i = 0; i < in.size(); ++i)
      g.D(static_cast<long>(k), static_cast<long>(i)) = D(out[k], in[i]);
  }
  return g;
}

Descriptor ToDescriptor(const ClosedLoopBlocks& b) {
  const int nq = b.nq(), nw = b.nw(), n = b.states();
  const int nu = static_cast<int>(b.inputs.size()), ny = static_cast<int>(b.outputs.size());
  Descriptor d;
  Triplets te, ta, tb, tc, td;
  for (int i = 0; i < nq; ++i) {
    te.emplace_back(i, i, 1.0);
    ta.emplace_back(i, nq + i, 1.0);
  }
  for (int k = 0; k < b.M.outerSize(); ++k)
    for (SparseMatrixD::InnerIterator it(b.M, k); it; ++it)
      te.emplace_back(nq + it.row(), nq + it.col(), it.value());
  for (int i = 0; i < nw; ++i) te.emplace_back(2 * nq + i, 2 * nq + i, 1.0);
  auto add_sparse = [](Triplets* t, const SparseMatrixD& m, int r0, int c0, double s) {
    for (int k = 0; k < m.outerSize(); ++k)
      for (SparseMatrixD::InnerIterator it(m, k); it; ++it)
        t->emplace_back(r0 + it.row(), c0 + it.col(), s * it.value());
  };
  auto add_dense = [](Triplets* t, const Eigen::MatrixXd& m, int r0, int c0) {
    for (int c = 0; c < m.cols(); ++c)
      for (int r = 0; r < m.rows(); ++r)
        if (m(r, c) != 0.0) t->emplace_back(r0 + r, c0 + c, m(r, c));
  };
  add_sparse(&ta, b.Kp, nq, 0, -1.0);
  add_sparse(&ta, b.D, nq, nq, -1.0);
  add_sparse(&ta, b.Fw, nq, 2 * nq, 1.0);
  add_dense(&ta, b.Awq, 2 * nq, 0);
  add_dense(&ta, b.Awv, 2 * nq, nq);
  add_dense(&ta, b.Aw, 2 * nq, 2 * nq);
  add_sparse(&tb, b.Fu, nq, 0, 1.0);
  add_dense(&tb, b.Bw, 2 * nq, 0);
  add_dense(&tc, b.Cq, 0, 0);
  add_dense(&tc, b.Cv, 0, nq);
  add_dense(&tc, b.Cw, 0, 2 * nq);
  add_dense(&td, b.Du, 0, 0);
  d.E.resize(n, n);
  d.E.setFromTriplets(te.begin(), te.end());
  d.A.resize(n, n);
  d.A.setFromTriplets(ta.begin(), ta.end());
  d.B.resize(n, nu);
  d.B.setFromTriplets(tb.begin(), tb.end());
  d.C.resize(ny, n);
  d.C.setFromTriplets(tc.begin(), tc.end());
  d.D.resize(ny, nu);
  d.D.setFromTriplets(td.begin(), td.end());
  d.nq = nq;
  for (int i = 0; i < nq; ++i) d.states.push_back({fmt::format("q{}", i), "m or rad", "structure"});
  for (int i = 0; i < nq; ++i)
    d.states.push_back({fmt::format("v{}", i), "m/s or rad/s", "structure"});
  for (const auto& s : b.w_states) d.states.push_back(s);
  d.inputs = b.inputs;
  d.outputs = b.outputs;
  return d;
}

SparseStateSpace ToStateSpace(const Descriptor& d) {
  // E = blkdiag(I, M, I): only the velocity rows need M^-1.
  const int nq = d.nq;
  SparseMatrixD M = d.E.block(nq, nq, nq, nq);
  Eigen::SparseLU<SparseMatrixD> lu;
  lu.compute(M);
  if (lu.info() != Eigen::Success)
    throw std::invalid_argument("export: the mass matrix is singular");
  auto solve_rows = [&](const SparseMatrixD& X) {
    // Returns X with rows nq..2nq-1 replaced by M^-1 X(rows).
    SparseMatrixD rows = X.middleRows(nq, nq);
    Eigen::MatrixXd dense = lu.solve(Eigen::MatrixXd(rows));
    Triplets t;
    for (int k = 0; k < X.outerSize(); ++k)
      for (SparseMatrixD::InnerIterator it(X, k); it; ++it)
        if (it.row() < nq || it.row() >= 2 * nq) t.emplace_back(it.row(), it.col(), it.value());
    // Only exact zeros are dropped (a diagonal, lumped M keeps A sparse).
    for (int c = 0; c < dense.cols(); ++c)
      for (int r = 0; r < nq; ++r)
        if (dense(r, c) != 0.0) t.emplace_back(nq + r, c, dense(r, c));
    SparseMatrixD out(X.rows(), X.cols());
    out.setFromTriplets(t.begin(), t.end());
    return out;
  };
  SparseStateSpace s;
  s.A = solve_rows(d.A);
  s.B = solve_rows(d.B);
  s.C = d.C;
  s.D = d.D;
  return s;
}

namespace {

// H(j w) = C (j w E - A)^-1 B + D of a descriptor for selected inputs and
// outputs, one frequency at a time; the sparse symbolic analysis is reused.
class DescriptorSolver {
 public:
  using SparseMatrixC = Eigen::SparseMatrix<cd>;
  DescriptorSolver(const Descriptor& d, const std::vector<int>& inputs,
                   const std::vector<int>& outputs)
      : E_(d.E.cast<cd>()), A_(d.A.cast<cd>()) {
    const long nu = static_cast<long>(inputs.size()), ny = static_cast<long>(outputs.size());
    B_.resize(d.A.rows(), nu);
    for (long k = 0; k < nu; ++k)
      B_.col(k) = Eigen::VectorXd(d.B.col(inputs[static_cast<size_t>(k)])).cast<cd>();
    C_.resize(ny, d.A.cols());
    for (long k = 0; k < ny; ++k)
      C_.row(k) = Eigen::RowVectorXd(d.C.row(outputs[static_cast<size_t>(k)])).cast<cd>();
    D_.resize(ny, nu);
    for (long r = 0; r < ny; ++r)
      for (long c = 0; c < nu; ++c)
        D_(r, c) = d.D.coeff(outputs[static_cast<size_t>(r)], inputs[static_cast<size_t>(c)]);
  }
  Eigen::MatrixXcd Evaluate(double w) {
    SparseMatrixC P = cd(0.0, w) * E_ - A_;
    P.makeCompressed();
    if (!analysed_) {
      lu_.analyzePattern(P);
      analysed_ = true;
    }
    lu_.factorize(P);
    if (lu_.info() != Eigen::Success)
      throw std::runtime_error(fmt::format("frequency response: singular at {} rad/s", w));
    return C_ * lu_.solve(B_) + D_;
  }

 private:
  SparseMatrixC E_, A_;
  Eigen::MatrixXcd B_, C_, D_;
  Eigen::UmfPackLU<SparseMatrixC> lu_;
  bool analysed_ = false;
};

}  // namespace

std::vector<Eigen::MatrixXcd> FrequencyResponse(const Descriptor& d, const std::vector<double>& w,
                                                const std::vector<int>& inputs,
                                                const std::vector<int>& outputs) {
  DescriptorSolver solver(d, inputs, outputs);
  std::vector<Eigen::MatrixXcd> out;
  out.reserve(w.size());
  for (double wk : w) out.push_back(solver.Evaluate(wk));
  return out;
}

namespace {

// The per-axis controllers at w and the indices of command_in / ctrl_in.
struct AxisClosure {
  std::vector<int> command, ctrl_in;  // into the kOpen inputs / outputs
};

AxisClosure FindClosure(const ClosedLoopDefinition& def, const std::vector<SignalInfo>& inputs,
                        const std::vector<SignalInfo>& outputs) {
  AxisClosure c;
  for (const auto& b : def.bearings)
    for (int a = 0; a < 2; ++a) {
      c.command.push_back(SignalIndex(inputs, signal_name::CommandIn(b.name, a)));
      c.ctrl_in.push_back(SignalIndex(outputs, signal_name::CtrlIn(b.name, a)));
    }
  return c;
}

Eigen::VectorXcd Controllers(const ClosedLoopDefinition& def, double omega, double w) {
  Eigen::VectorXcd k(static_cast<long>(def.controllers.size()));
  for (size_t j = 0; j < def.controllers.size(); ++j)
    k(static_cast<long>(j)) =
        AxisControllerResponse(def.controllers[j], def.bearings[j / 2].amplifier, omega, w);
  return k;
}

// z = Pzd + Pzu (I - K Peu)^-1 K Ped.
Eigen::MatrixXcd CloseLoops(const Eigen::VectorXcd& K, const Eigen::MatrixXcd& Pzd,
                            const Eigen::MatrixXcd& Pzu, const Eigen::MatrixXcd& Ped,
                            const Eigen::MatrixXcd& Peu) {
  const long na = K.size();
  const Eigen::MatrixXcd I_KP = Eigen::MatrixXcd::Identity(na, na) - K.asDiagonal() * Peu;
  const Eigen::MatrixXcd U = I_KP.partialPivLu().solve(K.asDiagonal() * Ped);
  return Pzd + Pzu * U;
}

}  // namespace

struct ClosedLoopFrequencyEvaluator::Impl {
  const ClosedLoopDefinition& def;
  double omega;
  long nu, ny, na;
  DescriptorSolver solver;  // the kOpen plant, inputs + command_in, outputs + ctrl_in

  // The kOpen plant's solver for `inputs` / `outputs` plus the closure's signals.
  static std::unique_ptr<Impl> Make(const ClosedLoopDefinition& def, double omega,
                                    std::vector<int> inputs, std::vector<int> outputs) {
    const Descriptor d = ToDescriptor(AssembleClosedLoop(def, omega, ControllerForm::kOpen));
    const AxisClosure c = FindClosure(def, d.inputs, d.outputs);
    const long nu = static_cast<long>(inputs.size()), ny = static_cast<long>(outputs.size());
    inputs.insert(inputs.end(), c.command.begin(), c.command.end());
    outputs.insert(outputs.end(), c.ctrl_in.begin(), c.ctrl_in.end());
    return std::unique_ptr<Impl>(new Impl{def, omega, nu, ny, static_cast<long>(c.command.size()),
                                          DescriptorSolver(d, inputs, outputs)});
  }
};

ClosedLoopFrequencyEvaluator::ClosedLoopFrequencyEvaluator(const ClosedLoopDefinition& def,
                                                           double omega, std::vector<int> inputs,
                                                           std::vector<int> outputs)
    : impl_(Impl::Make(def, omega, std::move(inputs), std::move(outputs))) {}

ClosedLoopFrequencyEvaluator::~ClosedLoopFrequencyEvaluator() = default;

Eigen::MatrixXcd ClosedLoopFrequencyEvaluator::Evaluate(double w) {
  Impl& m = *impl_;
  const Eigen::MatrixXcd H = m.solver.Evaluate(w);
  const long nu = m.nu, ny = m.ny, na = m.na;
  return CloseLoops(Controllers(m.def, m.omega, w), H.topLeftCorner(ny, nu),
                    H.topRightCorner(ny, na), H.bottomLeftCorner(na, nu),
                    H.bottomRightCorner(na, na));
}

std::vector<Eigen::MatrixXcd> ClosedLoopFrequencyResponse(const ClosedLoopDefinition& def,
                                                          double omega,
                                                          const std::vector<double>& w,
                                                          const std::vector<int>& inputs,
                                                          const std::vector<int>& outputs) {
  ClosedLoopFrequencyEvaluator eval(def, omega, inputs, outputs);
  std::vector<Eigen::MatrixXcd> res;
  res.reserve(w.size());
  for (double wk : w) res.push_back(eval.Evaluate(wk));
  return res;
}

}  // namespace ambsynth

namespace ambsynth {

struct HarmonicSolver::Impl {
  using SparseMatrixC = Eigen::SparseMatrix<std::complex<double>>;
  SparseMatrixD K, M, D, Fw, Aw, Awq, Awv;  // sparse copies
  SparseMatrixD Bu;                         // stacked [Fu; Bw]
  Eigen::SparseMatrix<double> Cq, Cv, Cw, Du;
  std::vector<int> command, ctrl_in;  // kOpen inputs / outputs of the loop closure
  Eigen::UmfPackLU<SparseMatrixC> lu;
  bool analysed = false;
};

HarmonicSolver::HarmonicSolver(const ClosedLoopDefinition& def, const ClosedLoopBlocks& b)
    : def_(def), b_(b), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const AxisClosure c = FindClosure(def, b.inputs, b.outputs);
  m.command = c.command;
  m.ctrl_in = c.ctrl_in;
  m.K = b.Kp;
  m.M = b.M;
  m.D = b.D;
  m.Fw = b.Fw;
  m.Aw = b.Aw.sparseView(0.0, 0.0);
  m.Awq = b.Awq.sparseView(0.0, 0.0);
  m.Awv = b.Awv.sparseView(0.0, 0.0);
  const int nq = b.nq(), nw = b.nw(), nu = static_cast<int>(b.inputs.size());
  Eigen::MatrixXd Bstack = Eigen::MatrixXd::Zero(nq + nw, nu);
  Bstack.topRows(nq) = Eigen::MatrixXd(b.Fu);
  Bstack.bottomRows(nw) = b.Bw;
  m.Bu = Bstack.sparseView(0.0, 0.0);
  m.Cq = b.Cq.sparseView(0.0, 0.0);
  m.Cv = b.Cv.sparseView(0.0, 0.0);
  m.Cw = b.Cw.sparseView(0.0, 0.0);
  m.Du = b.Du.sparseView(0.0, 0.0);
}

HarmonicSolver::~HarmonicSolver() = default;

Eigen::MatrixXcd HarmonicSolver::Solve(double w, const Eigen::MatrixXcd& u) {
  using cd = std::complex<double>;
  Impl& m = *impl_;
  const int nq = b_.nq(), nw = b_.nw();
  const cd jw(0.0, w);
  std::vector<Eigen::Triplet<cd>> t;
  auto add = [&](const SparseMatrixD& a, int r0, int c0, cd s) {
    for (int k = 0; k < a.outerSize(); ++k)
      for (SparseMatrixD::InnerIterator it(a, k); it; ++it)
        t.emplace_back(r0 + it.row(), c0 + it.col(), s * it.value());
  };
  add(m.K, 0, 0, 1.0);
  add(m.M, 0, 0, -w * w);
  add(m.D, 0, 0, jw);
  add(m.Fw, 0, nq, -1.0);
  add(m.Awq, nq, 0, -1.0);
  add(m.Awv, nq, 0, -jw);
  add(m.Aw, nq, nq, -1.0);
  for (int i = 0; i < nw; ++i) t.emplace_back(nq + i, nq + i, jw);
  Impl::SparseMatrixC P(nq + nw, nq + nw);
  P.setFromTriplets(t.begin(), t.end());
  P.makeCompressed();
  if (!m.analysed) {
    m.lu.analyzePattern(P);
    m.analysed = true;
  }
  m.lu.factorize(P);
  if (m.lu.info() != Eigen::Success)
    throw std::runtime_error(fmt::format("harmonic response: singular at {} rad/s", w));
  // Disturbance columns (u, padded with zero commands) and one column per
  // command_in, solved together; then the controllers close the loops.
  const long k = u.cols(), na = static_cast<long>(m.command.size());
  const long nu_all = m.Bu.cols();
  Eigen::MatrixXcd U = Eigen::MatrixXcd::Zero(nu_all, k + na);
  U.topLeftCorner(u.rows(), k) = u;
  for (long j = 0; j < na; ++j) U(m.command[static_cast<size_t>(j)], k + j) = 1.0;
  const Eigen::MatrixXcd rhs = m.Bu.cast<cd>() * U;
  const Eigen::MatrixXcd x = m.lu.solve(rhs);
  const Eigen::MatrixXcd q = x.topRows(nq), ws = x.bottomRows(nw);
  const Eigen::MatrixXcd Y =
      m.Cq.cast<cd>() * q + jw * (m.Cv.cast<cd>() * q) + m.Cw.cast<cd>() * ws + m.Du.cast<cd>() * U;
  Eigen::MatrixXcd Ped(na, k), Peu(na, na);
  for (long j = 0; j < na; ++j) {
    Ped.row(j) = Y.row(m.ctrl_in[static_cast<size_t>(j)]).head(k);
    Peu.row(j) = Y.row(m.ctrl_in[static_cast<size_t>(j)]).tail(na);
  }
  return CloseLoops(Controllers(def_, b_.omega, w), Y.leftCols(k), Y.rightCols(na), Ped, Peu);
}

}  // namespace ambsynth
