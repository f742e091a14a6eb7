#include "ambsynth/system/closed_loop.h"

#include <fmt/format.h>

#include <Eigen/SparseLU>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cmath>
#include <stdexcept>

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

}  // namespace

std::vector<SignalInfo> ClosedLoopInputs(const std::vector<BearingSpec>& bearings,
                                         const std::vector<int>& force_nodes) {
  std::vector<SignalInfo> v;
  for (const char* kind : {"runout", "inject"})
    for (const auto& b : bearings)
      for (const char* a : kAxis) {
        const std::string p = b.name + "." + a;
        const bool runout = kind[0] == 'r';
        v.push_back({std::string(kind) + "." + p, runout ? "m" : "V",
                     p + (runout ? ".sensor" : ".controller")});
      }
  for (int n : force_nodes)
    for (const char* a : kAxis)
      v.push_back({fmt::format("force.n{}.{}", n + 1, a), "N", "structure"});
  return v;
}

std::vector<SignalInfo> ClosedLoopOutputs(const std::vector<BearingSpec>& bearings,
                                          const std::vector<int>& output_nodes) {
  struct Kind {
    const char* name;
    const char* unit;
    const char* block;  // "" = structure
  };
  const Kind kinds[] = {{"disp", "m", ""},           {"ctrl_in", "V", "controller"},
                        {"sensor", "V", "sensor"},   {"current", "A", "current"},
                        {"voltage", "V", "current"}, {"command", "V", "controller"}};
  std::vector<SignalInfo> v;
  for (const Kind& k : kinds)
    for (const auto& b : bearings)
      for (const char* a : kAxis) {
        const std::string p = b.name + "." + a;
        v.push_back({std::string(k.name) + "." + p, k.unit,
                     std::string(k.block).empty() ? "structure" : p + "." + k.block});
      }
  for (int n : output_nodes)
    for (const char* a : kAxis) v.push_back({fmt::format("node{}.{}", n + 1, a), "m", "structure"});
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

int FindSignal(const std::vector<SignalInfo>& list, const std::string& name) {
  for (size_t i = 0; i < list.size(); ++i)
    if (list[i].name == name) return static_cast<int>(i);
  return -1;
}

ClosedLoopBlocks AssembleClosedLoop(const ClosedLoopDefinition& def, double omega) {
  const int nq = static_cast<int>(def.M.rows());
  const int nb = static_cast<int>(def.bearings.size());
  const int naxes = 2 * nb;
  if (static_cast<int>(def.controllers.size()) != naxes)
    throw std::invalid_argument("controllers: one per bearing axis is required");
  ClosedLoopBlocks b;
  b.omega = omega;
  b.M = def.M;
  b.D = def.C + omega * def.G;

  // Per-axis geometry and component models.
  struct AxisData {
    std::string prefix;
    Eigen::VectorXd t, s;  // actuator and sensor directions over free DOFs
    double Ki, Ks, R, L, Kpa, Kia, ga, Kb, Gs, ws;
    StateSpace ctrl;
    int ic = -1, z = -1, ys = -1, xc = -1;  // state offsets in w
  };
  std::vector<AxisData> ax(naxes);
  int nw = 0;
  for (int bi = 0; bi < nb; ++bi) {
    const BearingSpec& bs = def.bearings[bi];
    const Actuator act(bs.actuator);
    const Amplifier amp(bs.amplifier, act.Resistance(), act.Inductance());
    for (int a = 0; a < 2; ++a) {
      AxisData& d = ax[2 * bi + a];
      d.prefix = fmt::format("{}.{}", bs.name, kAxis[a]);
      const double axis_angle = bs.frame_angle + (a == 0 ? 0.0 : 0.5 * 3.14159265358979323846);
      d.t = NodeDirection(def, bs.rotor_node, bs.stator_node, axis_angle);
      const SensorSpec& sn = a == 0 ? bs.sensor_x : bs.sensor_y;
      const int meas = sn.node >= 0 ? sn.node : bs.rotor_node;
      const int ref = sn.reference_node == -2
                          ? -1
                          : (sn.reference_node >= 0 ? sn.reference_node : bs.stator_node);
      d.s = NodeDirection(def, meas, ref, bs.frame_angle + sn.angle);
      d.Ki = act.Ki();
      d.Ks = act.Ks();
      d.R = act.Resistance();
      d.L = act.Inductance();
      d.Kpa = amp.LoopGain();
      d.Kia = d.Kpa * d.R / d.L;
      d.ga = amp.gain();
      d.Kb = act.BackEmfCoefficient();
      d.Gs = sn.gain;
      d.ws = 2.0 * 3.14159265358979323846 * sn.bandwidth_hz;
      d.ctrl = RealizeController(def.controllers[2 * bi + a], omega);
      d.ic = nw++;
      d.z = nw++;
      if (d.ws > 0) d.ys = nw++;
      d.xc = nw;
      nw += d.ctrl.states();
    }
  }

  // Signals.
  for (const AxisData& d : ax) {
    b.w_states.resize(nw);
    b.w_states[d.ic] = {d.prefix + ".ic", "A", d.prefix + ".current"};
    b.w_states[d.z] = {d.prefix + ".current_loop_integral", "A*s", d.prefix + ".current"};
    if (d.ys >= 0) b.w_states[d.ys] = {d.prefix + ".sensor", "V", d.prefix + ".sensor"};
    for (int k = 0; k < d.ctrl.states(); ++k)
      b.w_states[d.xc + k] = {fmt::format("{}.controller.{}", d.prefix, k), "V",
                              d.prefix + ".controller"};
  }
  for (const AxisData& d : ax)
    b.inputs.push_back({"runout." + d.prefix, "m", d.prefix + ".sensor"});
  for (const AxisData& d : ax)
    b.inputs.push_back({"inject." + d.prefix, "V", d.prefix + ".controller"});
  for (int n : def.force_nodes)
    for (int a = 0; a < 2; ++a)
      b.inputs.push_back({fmt::format("force.n{}.{}", n + 1, kAxis[a]), "N", "structure"});
  const int nu = static_cast<int>(b.inputs.size());
  const int in_runout = 0, in_inject = naxes, in_force = 2 * naxes;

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
  {
    Triplets tw, tu;
    for (const AxisData& d : ax)
      for (int i = 0; i < nq; ++i)
        if (d.t(i) != 0) tw.emplace_back(i, d.ic, d.Ki * d.t(i));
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
    e[j] = y[j];
    e[j].u(in_inject + j) += 1.0;
    // Controller: xc' = Ac xc + Bc e, u = Cc xc + Dc e.
    const StateSpace& c = d.ctrl;
    const int m = c.states();
    if (m > 0) {
      b.Aw.block(d.xc, d.xc, m, m) += c.A;
      for (int k = 0; k < m; ++k) {
        b.Awq.row(d.xc + k) += c.B(k, 0) * e[j].q;
        b.Aw.row(d.xc + k) += c.B(k, 0) * e[j].w;
        b.Bw.row(d.xc + k) += c.B(k, 0) * e[j].u;
      }
    }
    u[j].q = c.D(0, 0) * e[j].q;
    u[j].w = c.D(0, 0) * e[j].w;
    u[j].u = c.D(0, 0) * e[j].u;
    for (int k = 0; k < m; ++k) u[j].w(d.xc + k) += c.C(0, k);
    // Current loop: L ic' = Kpa (ga u - ic) + Kia z - R ic - Kb t^T q';  z' = ga u - ic.
    b.Awq.row(d.ic) += (d.Kpa * d.ga / d.L) * u[j].q;
    b.Aw.row(d.ic) += (d.Kpa * d.ga / d.L) * u[j].w;
    b.Bw.row(d.ic) += (d.Kpa * d.ga / d.L) * u[j].u;
    b.Aw(d.ic, d.ic) -= (d.Kpa + d.R) / d.L;
    b.Aw(d.ic, d.z) += d.Kia / d.L;
    b.Awv.row(d.ic) -= (d.Kb / d.L) * d.t.transpose();
    b.Awq.row(d.z) += d.ga * u[j].q;
    b.Aw.row(d.z) += d.ga * u[j].w;
    b.Bw.row(d.z) += d.ga * u[j].u;
    b.Aw(d.z, d.ic) -= 1.0;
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
    add_out({"disp." + d.prefix, "m", "structure"}, f);
    vrows.push_back(Eigen::RowVectorXd::Zero(nq));
  }
  for (int j = 0; j < naxes; ++j) {
    add_out({"ctrl_in." + ax[j].prefix, "V", ax[j].prefix + ".controller"}, e[j]);
    vrows.push_back(Eigen::RowVectorXd::Zero(nq));
  }
  for (int j = 0; j < naxes; ++j) {
    add_out({"sensor." + ax[j].prefix, "V", ax[j].prefix + ".sensor"}, y[j]);
    vrows.push_back(Eigen::RowVectorXd::Zero(nq));
  }
  for (int j = 0; j < naxes; ++j) {
    Form f = zero_form();
    f.w(ax[j].ic) = 1.0;
    add_out({"current." + ax[j].prefix, "A", ax[j].prefix + ".current"}, f);
    vrows.push_back(Eigen::RowVectorXd::Zero(nq));
  }
  for (int j = 0; j < naxes; ++j) {
    const AxisData& d = ax[j];
    // v = Kpa (ga u - ic) + Kia z
    Form f = zero_form();
    f.q = d.Kpa * d.ga * u[j].q;
    f.w = d.Kpa * d.ga * u[j].w;
    f.u = d.Kpa * d.ga * u[j].u;
    f.w(d.ic) -= d.Kpa;
    f.w(d.z) += d.Kia;
    add_out({"voltage." + d.prefix, "V", d.prefix + ".current"}, f);
    vrows.push_back(Eigen::RowVectorXd::Zero(nq));
  }
  for (int j = 0; j < naxes; ++j) {
    add_out({"command." + ax[j].prefix, "V", ax[j].prefix + ".controller"}, u[j]);
    vrows.push_back(Eigen::RowVectorXd::Zero(nq));
  }
  for (int n : def.output_nodes)
    for (int a = 0; a < 2; ++a) {
      Form f = zero_form();
      const int dof = def.free_index.at(4 * n + a);
      if (dof >= 0) f.q(dof) = 1.0;
      add_out({fmt::format("node{}.{}", n + 1, kAxis[a]), "m", "structure"}, f);
      vrows.push_back(Eigen::RowVectorXd::Zero(nq));
    }
  // The names are those the study layer validates against (ClosedLoopInputs/Outputs).
  {
    const auto in = ClosedLoopInputs(def.bearings, def.force_nodes);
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
  const int n = static_cast<int>(d.A.rows());
  int nq = 0;
  while (nq < n && d.states[nq].block == "structure" && d.states[nq].name[0] == 'q') ++nq;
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

std::vector<Eigen::MatrixXcd> FrequencyResponse(const Descriptor& d, const std::vector<double>& w,
                                                const std::vector<int>& inputs,
                                                const std::vector<int>& outputs) {
  using SparseMatrixC = Eigen::SparseMatrix<cd>;
  std::vector<Eigen::MatrixXcd> out;
  const SparseMatrixC E = d.E.cast<cd>(), A = d.A.cast<cd>();
  Eigen::MatrixXcd B(d.A.rows(), inputs.size());
  for (size_t k = 0; k < inputs.size(); ++k)
    B.col(k) = Eigen::VectorXd(d.B.col(inputs[k])).cast<cd>();
  Eigen::MatrixXcd C(outputs.size(), d.A.cols());
  for (size_t k = 0; k < outputs.size(); ++k)
    C.row(k) = Eigen::RowVectorXd(d.C.row(outputs[k])).cast<cd>();
  Eigen::MatrixXcd D(outputs.size(), inputs.size());
  for (size_t r = 0; r < outputs.size(); ++r)
    for (size_t c = 0; c < inputs.size(); ++c) D(r, c) = d.D.coeff(outputs[r], inputs[c]);
  Eigen::UmfPackLU<SparseMatrixC> lu;
  bool analysed = false;
  for (double wk : w) {
    SparseMatrixC P = cd(0.0, wk) * E - A;
    P.makeCompressed();
    if (!analysed) {
      lu.analyzePattern(P);
      analysed = true;
    }
    lu.factorize(P);
    if (lu.info() != Eigen::Success)
      throw std::runtime_error(fmt::format("frequency response: singular at {} rad/s", wk));
    Eigen::MatrixXcd X = lu.solve(B);
    out.push_back(C * X + D);
  }
  return out;
}

}  // namespace ambsynth

namespace ambsynth {

struct HarmonicSolver::Impl {
  using SparseMatrixC = Eigen::SparseMatrix<std::complex<double>>;
  SparseMatrixD K, M, D, Fw, Aw, Awq, Awv;  // sparse copies
  SparseMatrixD Bu;                         // stacked [Fu; Bw]
  Eigen::SparseMatrix<double> Cq, Cv, Cw, Du;
  Eigen::UmfPackLU<SparseMatrixC> lu;
  bool analysed = false;
};

HarmonicSolver::HarmonicSolver(const ClosedLoopBlocks& b) : b_(b), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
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
  const Eigen::MatrixXcd rhs = m.Bu.cast<cd>() * u;
  const Eigen::MatrixXcd x = m.lu.solve(rhs);
  const Eigen::MatrixXcd q = x.topRows(nq), ws = x.bottomRows(nw);
  return m.Cq.cast<cd>() * q + jw * (m.Cv.cast<cd>() * q) + m.Cw.cast<cd>() * ws +
         m.Du.cast<cd>() * u;
}

}  // namespace ambsynth
