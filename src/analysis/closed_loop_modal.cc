#include "ambsynth/analysis/closed_loop_modal.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ambsynth/analysis/full_refine.h"
#include "ambsynth/control/digital.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/linalg/sampled.h"

namespace ambsynth {

namespace {
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
using cd = std::complex<double>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

bool ModeExclusion::Matches(const Mode& m) const {
  if (m.freq_hz < above_hz) return false;
  if (below_hz > 0 && !(m.freq_hz < below_hz)) return false;
  if (label.empty()) return true;
  return m.label == label || m.label.rfind(label + ".", 0) == 0;
}

double DefaultStabilityBandHz(const std::vector<ControllerSpec>& controllers, double max_speed) {
  double top = 0.0;
  const auto at = [&top](double w) {
    if (std::isfinite(w)) top = std::max(top, std::abs(w) / kTwoPi);
  };
  for (const auto& c : controllers) {
    if (c.kp != 0 && c.tau_p > 0) at(1.0 / c.tau_p);
    if (c.kd != 0 && c.tau_d > 0) at(1.0 / c.tau_d);
    if (c.kint != 0 && c.tau_int > 0) at(1.0 / c.tau_int);
    if (c.lowpass > 0) at(c.lowpass);
    for (const auto& l : c.leads) {
      if (l.centre > 0) {
        at(l.centre * std::sqrt(l.gain));
        at(l.centre / std::sqrt(l.gain));
      } else {
        at(l.p0);
        at(l.z0);
      }
    }
    for (const auto& n : c.notches) at(n.tracking ? n.harmonic * max_speed : n.centre);
    if (c.delay > 0) at(std::max(c.delay_order, 1) / c.delay);
  }
  return top > 0 ? top : 1000.0;
}

StabilityOverSpeed SummariseStability(const std::vector<double>& speeds,
                                      const std::vector<StabilityMetrics>& per_speed) {
  StabilityOverSpeed v;
  v.speeds = static_cast<int>(per_speed.size());
  v.spectral_abscissa_max = -std::numeric_limits<double>::infinity();
  v.min_damping_ratio = std::numeric_limits<double>::infinity();
  v.max_stable_freq_hz = std::numeric_limits<double>::infinity();
  v.worst_damping_ratio = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < per_speed.size(); ++i) {
    const StabilityMetrics& s = per_speed[i];
    const double w = i < speeds.size() ? speeds[i] : 0.0;
    if (!s.stable) {
      if (v.unstable_speeds++ == 0) v.first_unstable_speed = w;
      v.last_unstable_speed = w;
      v.stable = false;
    }
    if (!s.verdict_converged) ++v.unconverged_speeds;
    v.spectral_abscissa_max = std::max(v.spectral_abscissa_max, s.spectral_abscissa);
    v.min_damping_ratio = std::min(v.min_damping_ratio, s.min_damping_ratio);
    v.max_stable_freq_hz = std::min(v.max_stable_freq_hz, s.max_stable_freq_hz);
    if (s.worst_damping_ratio < v.worst_damping_ratio) {
      v.worst_damping_ratio = s.worst_damping_ratio;
      v.worst_freq_hz = s.worst_freq_hz;
      v.worst_real = s.worst_real;
      v.worst_label = s.worst_label;
      v.worst_speed = w;
    }
    if (s.lowest_unstable_hz > 0)
      v.lowest_unstable_hz = v.lowest_unstable_hz > 0
                                 ? std::min(v.lowest_unstable_hz, s.lowest_unstable_hz)
                                 : s.lowest_unstable_hz;
    v.unstable_modes_max = std::max(v.unstable_modes_max, s.unstable_modes);
    v.excluded_max = std::max(v.excluded_max, s.excluded);
    v.refused_max = std::max(v.refused_max, s.refused);
    v.excluded_unstable_max = std::max(v.excluded_unstable_max, s.excluded_unstable);
    v.undecided_max = std::max(v.undecided_max, s.undecided);
  }
  if (per_speed.empty()) {
    v.spectral_abscissa_max = v.min_damping_ratio = v.max_stable_freq_hz = 0.0;
    v.worst_damping_ratio = 0.0;
  }
  // Counted verdicts (analysis/stability_count.h) have no eigenvalues: their
  // NaN metrics stay NaN over the speeds rather than vanish in the extremes.
  for (const StabilityMetrics& s : per_speed)
    if (std::isnan(s.spectral_abscissa)) {
      v.spectral_abscissa_max = v.min_damping_ratio = v.max_stable_freq_hz =
          std::numeric_limits<double>::quiet_NaN();
      v.worst_damping_ratio = v.worst_freq_hz = v.worst_real =
          std::numeric_limits<double>::quiet_NaN();
    }
  return v;
}

ModalLoopGain::ModalLoopGain(const Eigen::VectorXcd& values, const Eigen::MatrixXcd& vectors,
                             const Eigen::MatrixXd& B_inject, const Eigen::MatrixXd& C_ctrl,
                             const Eigen::MatrixXd& D, const Eigen::MatrixXcd* vectors_inverse,
                             double T)
    : values_(values), D_(D.diagonal()), T_(T) {
  const Eigen::MatrixXcd CR = C_ctrl.cast<cd>() * vectors;
  const Eigen::MatrixXcd RB =
      vectors_inverse ? Eigen::MatrixXcd(*vectors_inverse * B_inject.cast<cd>())
                      : Eigen::MatrixXcd(vectors.partialPivLu().solve(B_inject.cast<cd>()));
  // Residues of the diagonal entries S_jj: (C R)_jk (R^-1 B)_kj.
  RC_.resize(values.size(), D.rows());
  for (long k = 0; k < values.size(); ++k)
    for (long j = 0; j < D.rows(); ++j) RC_(k, j) = CR(j, k) * RB(k, j);
}

Eigen::VectorXcd ModalLoopGain::Sensitivity(double w) const {
  const long na = D_.size();
  Eigen::VectorXcd s = D_.cast<cd>();
  const cd x = T_ > 0 ? std::exp(cd(0.0, w * T_)) : cd(0.0, w);
  // Plain complex arithmetic (no inf/NaN recovery of std::complex operators):
  // the terms are finite away from the eigenvalues themselves.
  for (long k = 0; k < values_.size(); ++k) {
    const double dr = x.real() - values_(k).real(), di = x.imag() - values_(k).imag();
    const double den = dr * dr + di * di;
    const double rr = dr / den, ri = -di / den;
    for (long j = 0; j < na; ++j) {
      const cd a = RC_(k, j);
      s(j) += cd(a.real() * rr - a.imag() * ri, a.real() * ri + a.imag() * rr);
    }
  }
  return s;
}

double ModalLoopGain::MaxLoopGain(double w, int* axis) const {
  const Eigen::VectorXcd s = Sensitivity(w);
  double best = -1.0;
  for (long j = 0; j < s.size(); ++j) {
    const double l = std::abs(1.0 / s(j) - 1.0);
    if (l > best || std::isnan(l)) {
      best = std::isnan(l) ? std::numeric_limits<double>::infinity() : l;
      if (axis) *axis = static_cast<int>(j);
    }
  }
  return best;
}

namespace {

// Peak of max_j |L_j| on the refined grid around a mode at w (see header).
double PeakLoopGain(const ModalLoopGain& g, double w, double zeta, double* at, int* axis) {
  const double delta = std::clamp(10.0 * std::abs(zeta), 0.02, 0.2);
  double lo = w * (1.0 - delta), hi = w * (1.0 + delta);
  double best = -1.0, best_w = w;
  int best_axis = -1;
  for (int level = 0; level < 3; ++level) {
    const int points = level == 0 ? 41 : 21;
    const double step = (hi - lo) / (points - 1);
    for (int i = 0; i < points; ++i) {
      const double wi = lo + i * step;
      int ax = -1;
      const double v = g.MaxLoopGain(wi, &ax);
      if (v > best) {
        best = v;
        best_w = wi;
        best_axis = ax;
      }
    }
    lo = std::max(best_w - step, 0.0);
    hi = best_w + step;
  }
  *at = best_w;
  *axis = best_axis;
  return best;
}

// The rows of R^-1 (R the right eigenvectors) from the left eigenvectors:
// w_k^H = l_k^H / (l_k^H r_k); within a cluster of (nearly) equal eigenvalues
// the left vectors are not biorthogonal to the right ones, and the cluster's
// rows are M^-1 L_c^H with M = L_c^H R_c.
Eigen::MatrixXcd InverseFromLeftVectors(const GeneralEigenResult& e) {
  const long n = e.values.size();
  Eigen::MatrixXcd W(n, n);
  std::vector<bool> done(static_cast<size_t>(n), false);
  for (long k = 0; k < n; ++k) {
    if (done[static_cast<size_t>(k)]) continue;
    std::vector<long> c{k};
    const double scale = std::max(std::abs(e.values(k)), 1e-300);
    for (long j = k + 1; j < n; ++j)
      if (!done[static_cast<size_t>(j)] && std::abs(e.values(j) - e.values(k)) <= 1e-8 * scale)
        c.push_back(j);
    const long m = static_cast<long>(c.size());
    Eigen::MatrixXcd Lh(m, n), Rc(n, m);
    for (long i = 0; i < m; ++i) {
      Lh.row(i) = e.left_vectors.col(c[static_cast<size_t>(i)]).adjoint();
      Rc.col(i) = e.vectors.col(c[static_cast<size_t>(i)]);
      done[static_cast<size_t>(c[static_cast<size_t>(i)])] = true;
    }
    const Eigen::MatrixXcd rows = (Lh * Rc).partialPivLu().solve(Lh);
    for (long i = 0; i < m; ++i) W.row(c[static_cast<size_t>(i)]) = rows.row(i);
  }
  return W;
}

}  // namespace

ClosedLoopBasis ComputeClosedLoopBasis(const RotorModel& model, const SparseMatrixD& basis_K,
                                       const ClosedLoopModalOptions& options, double band_hz) {
  ClosedLoopBasis b;
  b.band_hz = band_hz;
  ModalOptions mo;
  mo.max_frequency_hz = band_hz;
  mo.modes = options.modes;
  mo.shift = options.shift;
  mo.refine = false;
  ModalSolver basis(model, mo, basis_K, model.C());
  if (!basis.ok()) {
    b.ok = false;
    b.message = basis.message();
    return b;
  }
  const int nf = static_cast<int>(basis.basis().cols());
  b.n = basis.retained_modes();
  b.n_check = options.check_modes > 0 ? options.check_modes : b.n + std::max(8, b.n / 4);
  b.n_check = std::min(std::max(b.n_check, b.n), nf);
  b.mac_length = basis.mac_length();
  b.phi = basis.basis().leftCols(b.n_check);
  const double floor = mo.shift > 0 ? mo.shift : std::pow(kTwoPi * 10.0, 2);
  b.scale.resize(b.n_check);
  for (int k = 0; k < b.n_check; ++k)
    b.scale(k) = std::sqrt(std::max(basis.basis_omega2()(k), floor));
  return b;
}

ClosedLoopModalSolver::ClosedLoopModalSolver(const RotorModel& model, ClosedLoopDefinition def,
                                             const SparseMatrixD& basis_K,
                                             const ClosedLoopModalOptions& options,
                                             double max_speed)
    : model_(model), def_(std::move(def)), options_(options) {
  const double band =
      options_.band_hz > 0 ? options_.band_hz : DefaultStabilityBandHz(def_.controllers, max_speed);
  Adopt(std::make_shared<const ClosedLoopBasis>(
      ComputeClosedLoopBasis(model_, basis_K, options_, band)));
}

ClosedLoopModalSolver::ClosedLoopModalSolver(const RotorModel& model, ClosedLoopDefinition def,
                                             std::shared_ptr<const ClosedLoopBasis> basis,
                                             const ClosedLoopModalOptions& options)
    : model_(model), def_(std::move(def)), options_(options) {
  Adopt(std::move(basis));
}

void ClosedLoopModalSolver::Adopt(std::shared_ptr<const ClosedLoopBasis> basis) {
  basis_ = std::move(basis);
  band_hz_ = basis_->band_hz;
  ok_ = basis_->ok;
  message_ = basis_->message;
  n_ = basis_->n;
  n_check_ = basis_->n_check;
  mac_length_ = basis_->mac_length;
  phi_ = &basis_->phi;
  scale_ = &basis_->scale;
}

ClosedLoopModalSolver::~ClosedLoopModalSolver() = default;

Eigen::MatrixXd ClosedLoopModalSolver::ReducedMatrix(double omega, int m, Eigen::MatrixXd* Bout,
                                                     Eigen::MatrixXd* Cout, Eigen::MatrixXd* Dout,
                                                     Eigen::MatrixXd* Tout) const {
  return Reduce(AssembleClosedLoop(def_, omega), m, Bout, Cout, Dout, Tout);
}

Eigen::MatrixXd ClosedLoopModalSolver::ReducedOpenMatrix(double omega, int m, Eigen::MatrixXd* Bout,
                                                         Eigen::MatrixXd* Cout,
                                                         Eigen::MatrixXd* Dout,
                                                         Eigen::MatrixXd* Tout) const {
  return Reduce(AssembleClosedLoop(def_, omega, ControllerForm::kOpen), m, Bout, Cout, Dout, Tout);
}

Eigen::MatrixXd ClosedLoopModalSolver::Reduce(const ClosedLoopBlocks& b, int m,
                                              Eigen::MatrixXd* Bout, Eigen::MatrixXd* Cout,
                                              Eigen::MatrixXd* Dout, Eigen::MatrixXd* Tout) const {
  if (m <= 0) m = n_;
  m = std::min(m, n_check_);
  const Eigen::MatrixXd P = phi_->leftCols(m);
  const Eigen::VectorXd S = scale_->head(m);
  const Eigen::VectorXd Sinv = S.cwiseInverse();
  const Eigen::MatrixXd Mr = P.transpose() * (b.M * P);
  const Eigen::MatrixXd Kr = P.transpose() * (b.Kp * P);
  const Eigen::MatrixXd Dr = P.transpose() * (b.D * P);
  const Eigen::MatrixXd Fr = P.transpose() * Eigen::MatrixXd(b.Fw);
  const Eigen::MatrixXd Fur = P.transpose() * Eigen::MatrixXd(b.Fu);
  const Eigen::LLT<Eigen::MatrixXd> mr(Mr);
  const int nw = b.nw(), n = 2 * m + nw, nu = static_cast<int>(b.inputs.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  A.block(0, m, m, m) = S.asDiagonal();
  A.block(m, 0, m, m) = -mr.solve(Kr * Sinv.asDiagonal());
  A.block(m, m, m, m) = -mr.solve(Dr);
  A.block(m, 2 * m, m, nw) = mr.solve(Fr);
  A.block(2 * m, 0, nw, m) = b.Awq * P * Sinv.asDiagonal();
  A.block(2 * m, m, nw, m) = b.Awv * P;
  A.block(2 * m, 2 * m, nw, nw) = b.Aw;
  if (Bout) {
    Bout->setZero(n, nu);
    Bout->block(m, 0, m, nu) = mr.solve(Fur);
    Bout->block(2 * m, 0, nw, nu) = b.Bw;
  }
  if (Cout) {
    const int ny = static_cast<int>(b.outputs.size());
    Cout->setZero(ny, n);
    Cout->block(0, 0, ny, m) = b.Cq * P * Sinv.asDiagonal();
    Cout->block(0, m, ny, m) = b.Cv * P;
    Cout->block(0, 2 * m, ny, nw) = b.Cw;
  }
  if (Dout) *Dout = b.Du;
  if (Tout) {
    const int nq = b.nq();
    Tout->setZero(2 * nq + nw, n);
    Tout->block(0, 0, nq, m) = P * Sinv.asDiagonal();
    Tout->block(nq, m, nq, m) = P;
    Tout->block(2 * nq, 2 * m, nw, nw).setIdentity();
  }
  return A;
}

bool IsSampledData(const std::vector<ControllerSpec>& controllers) {
  for (const auto& c : controllers)
    if (c.digital.enabled()) return true;
  return false;
}

AnalysedLoop ClosedLoopModalSolver::Analysed(double omega, int m) const {
  if (m <= 0) m = n_;
  const bool sampled = IsSampledData(def_.controllers) && !options_.delay_model;
  return Build(
      AssembleClosedLoop(def_, omega, sampled ? ControllerForm::kOpen : ControllerForm::kStates),
      m);
}

AnalysedLoop ClosedLoopModalSolver::Build(const ClosedLoopBlocks& loop, int m) const {
  AnalysedLoop out;
  m = std::min(m <= 0 ? n_ : m, n_check_);
  out.structural_modes = m;
  out.full_states = loop.states();
  const int naxes = 2 * static_cast<int>(def_.bearings.size());
  std::vector<std::string> axis(naxes);
  for (int j = 0; j < naxes; ++j) axis[j] = signal_name::Axis(def_.bearings[j / 2].name, j % 2);
  Eigen::MatrixXd B, C, D;
  const Eigen::MatrixXd Ap = Reduce(loop, m, &B, &C, &D);
  const int np = static_cast<int>(Ap.rows());
  for (int k = 0; k < m; ++k)
    out.states.push_back({fmt::format("eta_scaled{}", k), "m*kg^0.5/s", "structure"});
  for (int k = 0; k < m; ++k)
    out.states.push_back({fmt::format("eta_rate{}", k), "m*kg^0.5/s", "structure"});
  for (const auto& w : loop.w_states) out.states.push_back(w);
  std::vector<int> inj(naxes), ctrl(naxes);
  for (int j = 0; j < naxes; ++j) {
    const std::string& bearing = def_.bearings[j / 2].name;
    inj[j] = SignalIndex(loop.inputs, signal_name::Inject(bearing, j % 2));
    ctrl[j] = SignalIndex(loop.outputs, signal_name::CtrlIn(bearing, j % 2));
    out.inputs.push_back(loop.inputs[inj[j]]);
    out.outputs.push_back(loop.outputs[ctrl[j]]);
  }
  const bool sampled =
      FindSignal(loop.inputs, signal_name::CommandIn(def_.bearings[0].name, 0)) >= 0;
  if (!sampled) {
    out.A = Ap;
    out.B.resize(np, naxes);
    out.C.resize(naxes, np);
    out.D.resize(naxes, naxes);
    for (int j = 0; j < naxes; ++j) {
      out.B.col(j) = B.col(inj[j]);
      out.C.row(j) = C.row(ctrl[j]);
      for (int i = 0; i < naxes; ++i) out.D(i, j) = D(ctrl[i], inj[j]);
    }
    return out;
  }
  // Sampled data: the plant sampled with its hold and delays, closed by the
  // discrete controllers.
  const LoopPlant plant = SampledPlant(loop, Ap, B, C, D, m);
  std::vector<StateSpace> chains(naxes);
  for (int j = 0; j < naxes; ++j) {
    const DiscreteStateSpace c = DiscretizeController(def_.controllers[j], loop.omega);
    chains[j] = StateSpace{c.A, c.B, c.C, c.D};
  }
  out.T = plant.T;
  out.Ap = Ap;
  for (size_t i = np; i < plant.states.size(); ++i) out.states.push_back(plant.states[i]);
  for (int j = 0; j < naxes; ++j)
    for (int i = 0; i < chains[j].states(); ++i)
      out.states.push_back(
          {fmt::format("{}.controller.{}", axis[j], i), "V", axis[j] + ".controller"});
  CloseAtControllers(plant, chains, &out.A, &out.B);
  const int n = static_cast<int>(out.A.rows());
  out.full_states += n - np;  // the plant's, plus the delay lines and the controllers
  out.C = Eigen::MatrixXd::Zero(naxes, n);
  out.C.leftCols(plant.C.cols()) = plant.C;
  out.D = Eigen::MatrixXd::Identity(naxes, naxes);
  return out;
}

LoopPlant ClosedLoopModalSolver::SampledPlant(const ClosedLoopBlocks& loop,
                                              const Eigen::MatrixXd& Ap, const Eigen::MatrixXd& B,
                                              const Eigen::MatrixXd& C, const Eigen::MatrixXd& D,
                                              int m) const {
  const int naxes = 2 * static_cast<int>(def_.bearings.size());
  const int np = static_cast<int>(Ap.rows());
  std::vector<std::string> axis(naxes);
  for (int j = 0; j < naxes; ++j) axis[j] = signal_name::Axis(def_.bearings[j / 2].name, j % 2);
  std::vector<int> ctrl(naxes), cmd(naxes);
  for (int j = 0; j < naxes; ++j) {
    const std::string& bearing = def_.bearings[j / 2].name;
    ctrl[j] = SignalIndex(loop.outputs, signal_name::CtrlIn(bearing, j % 2));
    cmd[j] = SignalIndex(loop.inputs, signal_name::CommandIn(bearing, j % 2));
  }
  const double T = def_.controllers[0].digital.SamplePeriod();
  Eigen::MatrixXd Bu(np, naxes), Ce(naxes, np);
  for (int j = 0; j < naxes; ++j) {
    Bu.col(j) = B.col(cmd[j]);
    Ce.row(j) = C.row(ctrl[j]);
    for (int i = 0; i < naxes; ++i)
      if (D(ctrl[i], cmd[j]) != 0.0)
        throw std::invalid_argument("digital: the controller input depends directly on its output");
    if (!def_.controllers[j].digital.enabled() || def_.controllers[j].digital.SamplePeriod() != T)
      throw std::invalid_argument(
          "digital: every axis needs the same digital sample rate for the sampled-data analysis");
  }
  struct Axis {
    Eigen::VectorXd g0, g1;
    int d = 0, lines = 0, v0 = 0;
  };
  std::vector<Axis> ax(naxes);
  std::vector<bool> done(naxes, false);
  Eigen::MatrixXd Phi;
  for (int j = 0; j < naxes; ++j) {
    if (done[j]) continue;
    const double tau =
        def_.controllers[j].digital.computation_delay + def_.bearings[j / 2].amplifier.delay;
    std::vector<int> group;
    for (int i = j; i < naxes; ++i)
      if (!done[i] &&
          def_.controllers[i].digital.computation_delay + def_.bearings[i / 2].amplifier.delay ==
              tau)
        group.push_back(i);
    Eigen::MatrixXd Bg(np, static_cast<long>(group.size()));
    for (size_t g = 0; g < group.size(); ++g) Bg.col(static_cast<long>(g)) = Bu.col(group[g]);
    const ZohDiscretization z = DiscretizeZoh(Ap, Bg, T, tau);
    if (Phi.size() == 0) Phi = z.Phi;
    for (size_t g = 0; g < group.size(); ++g) {
      Axis& a = ax[group[g]];
      a.g0 = z.Gamma0.col(static_cast<long>(g));
      a.g1 = z.Gamma1.col(static_cast<long>(g));
      a.d = z.whole_delay;
      a.lines = a.d + (a.g1.cwiseAbs().maxCoeff() > 0 ? 1 : 0);
      done[group[g]] = true;
    }
  }
  int n = np;
  for (int j = 0; j < naxes; ++j) {
    ax[j].v0 = n;
    n += ax[j].lines;
  }
  LoopPlant p;
  p.T = T;
  p.structural_modes = m;
  p.states.resize(np, {"plant", "", "structure"});
  for (int j = 0; j < naxes; ++j)
    for (int i = 0; i < ax[j].lines; ++i)
      p.states.push_back({fmt::format("{}.delay.{}", axis[j], i + 1), "V", axis[j] + ".delay"});
  // The plant's input at k is u[k - d] (the controller now, or a delay line)
  // and u[k - d - 1].
  p.A = Eigen::MatrixXd::Zero(n, n);
  p.B = Eigen::MatrixXd::Zero(n, naxes);
  p.C = Eigen::MatrixXd::Zero(naxes, n);
  p.A.topLeftCorner(np, np) = Phi;
  p.C.leftCols(np) = Ce;
  for (int j = 0; j < naxes; ++j) {
    const Axis& a = ax[j];
    if (a.d == 0)
      p.B.col(j).head(np) = a.g0;
    else
      p.A.block(0, a.v0 + a.d - 1, np, 1) += a.g0;
    if (a.lines > a.d) p.A.block(0, a.v0 + a.d, np, 1) += a.g1;
    if (a.lines > 0) {
      p.B(a.v0, j) = 1.0;
      for (int i = 1; i < a.lines; ++i) p.A(a.v0 + i, a.v0 + i - 1) = 1.0;
    }
  }
  return p;
}

LoopPlant ClosedLoopModalSolver::Plant(double omega, int m) const {
  if (m <= 0) m = n_;
  m = std::min(m, n_check_);
  const bool sampled = IsSampledData(def_.controllers) && !options_.delay_model;
  const ClosedLoopBlocks loop =
      AssembleClosedLoop(def_, omega, sampled ? ControllerForm::kOpen : ControllerForm::kPlant);
  Eigen::MatrixXd B, C, D;
  const Eigen::MatrixXd Ap = Reduce(loop, m, &B, &C, &D);
  if (sampled) return SampledPlant(loop, Ap, B, C, D, m);
  const int naxes = 2 * static_cast<int>(def_.bearings.size());
  LoopPlant p;
  p.structural_modes = m;
  p.A = Ap;
  p.B.resize(Ap.rows(), naxes);
  p.C.resize(naxes, Ap.cols());
  for (int j = 0; j < naxes; ++j) {
    const std::string& bearing = def_.bearings[j / 2].name;
    const int cmd = SignalIndex(loop.inputs, signal_name::CommandIn(bearing, j % 2));
    const int ctrl = SignalIndex(loop.outputs, signal_name::CtrlIn(bearing, j % 2));
    p.B.col(j) = B.col(cmd);
    p.C.row(j) = C.row(ctrl);
    for (int i = 0; i < naxes; ++i)
      if (D(SignalIndex(loop.outputs, signal_name::CtrlIn(def_.bearings[i / 2].name, i % 2)),
            cmd) != 0.0)
        throw std::invalid_argument("the controller input depends directly on its output");
  }
  for (int k = 0; k < 2 * m; ++k) p.states.push_back({"plant", "", "structure"});
  for (const auto& w : loop.w_states) p.states.push_back(w);
  return p;
}

LoopPlant ClosedLoopModalSolver::PortPlant(double omega, int m) const {
  if (sampled())
    throw std::invalid_argument(
        "the port form is continuous: the exact sampled-data loop samples the actuators too");
  if (m <= 0) m = n_;
  m = std::min(m, n_check_);
  const ClosedLoopBlocks loop = AssemblePortPlant(def_, omega);
  LoopPlant p;
  p.structural_modes = m;
  p.ports = true;
  p.A = Reduce(loop, m, &p.B, &p.C);
  for (int k = 0; k < 2 * m; ++k) p.states.push_back({"plant", "", "structure"});
  for (const auto& w : loop.w_states) p.states.push_back(w);
  return p;
}

std::vector<StateSpace> ClosedLoopModalSolver::Controllers(
    const std::vector<ControllerSpec>& controllers, double omega) const {
  const bool sampled = IsSampledData(controllers) && !options_.delay_model;
  std::vector<StateSpace> out;
  for (const ControllerSpec& c : controllers) {
    if (sampled) {
      const DiscreteStateSpace d = DiscretizeController(c, omega);
      out.push_back({d.A, d.B, d.C, d.D});
    } else {
      out.push_back(RealizeController(DelayModelController(c), omega));
    }
  }
  return out;
}

void CloseAtControllers(const LoopPlant& p, const std::vector<StateSpace>& k, Eigen::MatrixXd* A,
                        Eigen::MatrixXd* B_inject) {
  const int np = static_cast<int>(p.A.rows()), naxes = static_cast<int>(k.size());
  if (p.B.cols() != naxes || p.C.rows() != naxes)
    throw std::invalid_argument("CloseAtControllers: one controller per plant input is required");
  int n = np;
  std::vector<int> x0(naxes);
  for (int j = 0; j < naxes; ++j) {
    x0[j] = n;
    n += k[j].states();
  }
  A->setZero(n, n);
  B_inject->setZero(n, naxes);
  A->topLeftCorner(np, np) = p.A;
  for (int j = 0; j < naxes; ++j) {
    const StateSpace& c = k[j];
    const int nc = c.states();
    // u_j = Cc xc + Dc (e_j + inject_j), e_j = C_j x.
    Eigen::RowVectorXd u = Eigen::RowVectorXd::Zero(n);
    u.head(np) = c.D(0, 0) * p.C.row(j);
    if (nc > 0) u.segment(x0[j], nc) = c.C.row(0);
    for (int i = 0; i < np; ++i)
      if (p.B(i, j) != 0.0) {
        A->row(i) += p.B(i, j) * u;
        (*B_inject)(i, j) += p.B(i, j) * c.D(0, 0);
      }
    if (nc > 0) {
      A->block(x0[j], 0, nc, np) = c.B.col(0) * p.C.row(j);
      A->block(x0[j], x0[j], nc, nc) = c.A;
      B_inject->block(x0[j], j, nc, 1) = c.B.col(0);
    }
  }
}

bool ClosedLoopModalSolver::StableAt(double omega) const {
  if (!ok_) return false;
  const AnalysedLoop an = Analysed(omega);
  const GeneralEigenResult e = GeneralEigen(an.A, false, false);
  if (e.info != 0) return false;
  const double tol = options_.unstable_tolerance;
  bool stable = true;
  for (long k = 0; k < e.values.size(); ++k) {
    cd l = e.values(k);
    if (an.T > 0) l = cd(std::log(std::max(std::abs(l), 1e-300)) / an.T, std::arg(l) / an.T);
    if (l.real() > tol * std::abs(l)) stable = false;
  }
  if (stable || options_.exclusions.empty()) return stable;
  return Solve(omega).stability.stable;
}

ClosedLoopModalResult ClosedLoopModalSolver::Solve(double omega) const {
  ClosedLoopModalResult out;
  ModalResult& res = out.modal;
  res.speed = omega;
  res.retained_modes = n_;
  res.check_modes = n_check_;
  if (!ok_) {
    res.ok = false;
    res.message = message_;
    return out;
  }
  // One assembly serves both levels of the convergence check.
  const bool sampled = IsSampledData(def_.controllers) && !options_.delay_model;
  const ClosedLoopBlocks loop =
      AssembleClosedLoop(def_, omega, sampled ? ControllerForm::kOpen : ControllerForm::kStates);
  const AnalysedLoop an = Build(loop, n_);
  const Eigen::MatrixXd& A = an.A;
  const double T = an.T;
  const int m = an.structural_modes, n = static_cast<int>(A.rows());
  const int np = sampled ? static_cast<int>(an.Ap.rows()) : n;
  out.states = an.full_states;
  out.reduced_states = n;
  const GeneralEigenResult fine = GeneralEigen(A, true, true);
  if (fine.info != 0) {
    res.ok = false;
    res.message = fmt::format("dgeevx failed (info {})", fine.info);
    return out;
  }
  Eigen::VectorXcd check;
  if (n_check_ > n_) {
    const AnalysedLoop c = Build(loop, n_check_);
    out.check_states = static_cast<int>(c.A.rows());
    const GeneralEigenResult e = GeneralEigen(c.A, false, false);
    if (e.info != 0) {
      res.ok = false;
      res.message = fmt::format("dgeevx failed on the finer level (info {})", e.info);
      return out;
    }
    check = e.values;
  }
  // s-plane eigenvalue of an eigenvalue of the analysed model: itself, or
  // ln(z) / T on the principal branch.
  const auto to_s = [T](cd v) {
    if (T <= 0) return v;
    const double r = std::max(std::abs(v), 1e-300);
    return cd(std::log(r) / T, std::arg(v) / T);
  };

  const Eigen::MatrixXcd Rinv = InverseFromLeftVectors(fine);
  // A R, for every mode's residual at once (two real products).
  Eigen::MatrixXcd AR(n, n);
  AR.real() = A * fine.vectors.real();
  AR.imag() = A * fine.vectors.imag();
  const int naxes = 2 * static_cast<int>(def_.bearings.size());
  out.expansion =
      std::make_shared<const ModalLoopGain>(fine.values, fine.vectors, an.B, an.C, an.D, &Rinv, T);
  const ModalLoopGain& gain = *out.expansion;

  const double normA = A.cwiseAbs().colwise().sum().maxCoeff();
  const int nodes = model_.nodes();
  const double tol = options_.unstable_tolerance;
  const Eigen::MatrixXd P = phi_->leftCols(m);
  std::vector<cd> raw;  // the analysed model's eigenvalue of each mode, in res.modes order
  for (int k = 0; k < fine.values.size(); ++k) {
    const cd v = fine.values(k);
    const Eigen::VectorXcd& rv = fine.vectors.col(k);
    // Participation p_i = |(R^-1)_ki R_ik|.
    Eigen::VectorXd p(n);
    for (int i = 0; i < n; ++i) p(i) = std::abs(Rinv(k, i) * rv(i));
    const double total = p.sum();
    const double structural = total > 0 ? p.head(2 * m).sum() / total : 1.0;
    cd l = to_s(v);
    if (T > 0 && structural >= 0.5) {
      // Above Nyquist a sampled mode's frequency is defined modulo 2 pi / T;
      // the continuous plant's Rayleigh quotient on the mode picks the branch.
      const Eigen::VectorXcd x = rv.head(np);
      const cd rq = x.dot(an.Ap.cast<cd>() * x) / x.squaredNorm();
      const double turns = std::round((rq.imag() - l.imag()) * T / kTwoPi);
      l += cd(0.0, turns * kTwoPi / T);
    }
    if (l.imag() < 0) continue;
    Mode md;
    md.lambda = l;
    FillModalQuantities(&md);
    md.unstable = l.real() > tol * std::abs(l);
    md.structure_participation = structural;
    if (structural < 0.5 && n > 2 * m) {
      std::vector<std::pair<std::string, double>> blocks;
      for (int i = 2 * m; i < n; ++i) {
        const std::string& blk = an.states[static_cast<size_t>(i)].block;
        auto it = std::find_if(blocks.begin(), blocks.end(),
                               [&](const auto& x) { return x.first == blk; });
        if (it == blocks.end())
          blocks.emplace_back(blk, p(i));
        else
          it->second += p(i);
      }
      md.label = std::max_element(blocks.begin(), blocks.end(), [](const auto& a, const auto& b2) {
                   return a.second < b2.second;
                 })->first;
    }
    // Structural shape on the full DOFs.
    const Eigen::VectorXcd eta = rv.head(m).cwiseQuotient(scale_->head(m).cast<cd>());
    Eigen::VectorXcd q(P.rows());
    q.real() = P * eta.real();
    q.imag() = P * eta.imag();
    Eigen::VectorXcd full = model_.Expand(q);
    double big = 0.0;
    int at = 0;
    for (int nd = 0; nd < nodes; ++nd)
      for (int a = 0; a < 2; ++a)
        if (std::abs(full(4 * nd + a)) > big) {
          big = std::abs(full(4 * nd + a));
          at = 4 * nd + a;
        }
    if (big > 0) full *= std::conj(full(at)) / (big * big);
    md.shape = std::move(full);
    md.whirl = ClassifyWhirl(md.shape, nodes);
    const Eigen::VectorXcd resid = AR.col(k) - v * rv;
    md.backward_error = resid.norm() / (normA * rv.norm());
    if (check.size() > 0) {
      double best = std::numeric_limits<double>::infinity();
      for (int i = 0; i < check.size(); ++i) best = std::min(best, std::abs(check(i) - v));
      // Relative change of lambda; for z = e^{lambda T}, d lambda = dz / (z T).
      md.convergence_change = (T > 0 ? best / (std::max(std::abs(v), 1e-300) * T) : best) /
                              std::max(std::abs(l), 1e-300);
    } else {
      md.convergence_change = kNaN;
    }
    // Loop gains of the structural modes (and of any mode an exclusion may take out).
    bool wanted = structural >= 0.5;
    for (const auto& ex : options_.exclusions) wanted = wanted || ex.Matches(md);
    if (wanted && l.imag() > 0 && naxes > 0) {
      double w_at = 0.0;
      int axis = -1;
      md.loop_gain_peak = PeakLoopGain(gain, l.imag(), md.damping_ratio, &w_at, &axis);
      md.loop_gain_peak_hz = w_at / kTwoPi;
      md.loop_gain_axis = axis;
    }
    for (size_t e = 0; e < options_.exclusions.size(); ++e)
      if (options_.exclusions[e].Matches(md)) {
        md.exclusion = static_cast<int>(e);
        md.excluded = md.loop_gain_peak < options_.exclusions[e].max_loop_gain;
        break;
      }
    res.modes.push_back(std::move(md));
    raw.push_back(v);
  }

  // Close calls (continuous loops): a mode in the verdict within
  // kCloseCallDamping of the boundary is refined on the full model
  // (analysis/full_refine.h) and its side taken from there; one whose
  // refinement is not decided takes the nearest eigenvalue of the dense full
  // model. The finer level leaves its roots in that cone to the same refined
  // modes.
  const bool close_calls = T <= 0;
  int refined_unstable = 0;
  if (close_calls) {
    std::vector<size_t> at;
    std::vector<cd> cone;
    for (size_t i = 0; i < res.modes.size(); ++i)
      if (!res.modes[i].excluded &&
          std::abs(DampingRatioOf(res.modes[i].lambda)) <= kCloseCallDamping) {
        at.push_back(i);
        cone.push_back(res.modes[i].lambda);
      }
    if (!cone.empty()) {
      const Descriptor d = ToDescriptor(loop);
      const std::vector<RefinedRoot> r = RefineOnFullModel(d, cone);
      Eigen::VectorXcd dense;
      for (size_t j = 0; j < at.size(); ++j) {
        Mode& md = res.modes[at[j]];
        if (r[j].ok && r[j].decided) {
          md.lambda = r[j].lambda;
          md.backward_error = r[j].backward_error;
        } else {
          if (dense.size() == 0) {
            const GeneralEigenResult f =
                GeneralEigen(Eigen::MatrixXd(ToStateSpace(d).A), false, false);
            if (f.info != 0) {
              res.ok = false;
              res.message = fmt::format("dgeevx failed on the full model (info {})", f.info);
              return out;
            }
            dense = f.values;
          }
          long best = 0;
          for (long i = 1; i < dense.size(); ++i)
            if (std::abs(dense(i) - md.lambda) < std::abs(dense(best) - md.lambda)) best = i;
          md.lambda = dense(best).imag() < 0 ? std::conj(dense(best)) : dense(best);
          md.backward_error = 0.0;  // not an eigenpair of ours: the reference's value
        }
        const cd l = md.lambda;
        FillModalQuantities(&md);
        md.refined = true;
        md.unstable = l.real() > tol * std::abs(l);
        if (md.unstable) ++refined_unstable;
      }
    }
  }

  // The finer level's verdict: its unstable eigenvalues, unless nearest (in
  // the analysed model's own eigenvalues) to an excluded retained mode.
  StabilityMetrics& st = out.stability;
  int check_unstable = -1;
  if (check.size() > 0) {
    check_unstable = refined_unstable;
    for (int i = 0; i < check.size(); ++i) {
      const cd c = check(i), cs = to_s(c);
      if (cs.imag() < 0 && T <= 0) continue;  // each conjugate pair once (continuous)
      if (close_calls && std::abs(DampingRatioOf(cs)) <= kCloseCallDamping) continue;
      if (!(cs.real() > tol * std::abs(cs))) continue;
      size_t nearest = raw.size();
      double best = std::numeric_limits<double>::infinity();
      for (size_t r = 0; r < raw.size(); ++r)
        if (std::abs(raw[r] - c) < best || std::abs(raw[r] - std::conj(c)) < best) {
          best = std::min(std::abs(raw[r] - c), std::abs(raw[r] - std::conj(c)));
          nearest = r;
        }
      if (nearest < raw.size() && res.modes[nearest].excluded) continue;
      // A sampled conjugate pair: count the member with Im(z) >= 0 only.
      if (T > 0 && c.imag() < 0) continue;
      ++check_unstable;
    }
  }
  std::sort(res.modes.begin(), res.modes.end(), [](const Mode& a, const Mode& b2) {
    if (a.freq_hz != b2.freq_hz) return a.freq_hz < b2.freq_hz;
    return a.lambda.real() < b2.lambda.real();
  });

  // The verdict over the modes not excluded.
  st.spectral_abscissa = -std::numeric_limits<double>::infinity();
  st.min_damping_ratio = std::numeric_limits<double>::infinity();
  st.min_logdec = std::numeric_limits<double>::infinity();
  st.modes = static_cast<int>(res.modes.size());
  double lowest_unstable = std::numeric_limits<double>::infinity();
  for (const Mode& md : res.modes) {
    if (std::isfinite(md.convergence_change))
      st.max_convergence_change = std::max(st.max_convergence_change, md.convergence_change);
    res.max_backward_error = std::max(res.max_backward_error, md.backward_error);
    if (md.exclusion >= 0 && !md.excluded) {
      ++st.refused;
      st.refused_hz.push_back(md.freq_hz);
    }
    if (md.excluded) {
      ++st.excluded;
      st.excluded_hz.push_back(md.freq_hz);
      if (md.unstable) ++st.excluded_unstable;
      continue;
    }
    st.spectral_abscissa = std::max(st.spectral_abscissa, md.lambda.real());
    if (md.damping_ratio < st.min_damping_ratio) {
      st.min_damping_ratio = md.damping_ratio;
      st.worst_freq_hz = md.freq_hz;
      st.worst_real = md.lambda.real();
      st.worst_damping_ratio = md.damping_ratio;
      st.worst_label = md.label;
    }
    if (md.lambda.imag() > 0) st.min_logdec = std::min(st.min_logdec, md.logdec);
    if (!md.refined && std::isfinite(md.convergence_change) &&
        md.convergence_change * std::abs(md.lambda) >= std::abs(md.lambda.real()))
      ++st.undecided;
    if (md.unstable) {
      ++st.unstable_modes;
      lowest_unstable = std::min(lowest_unstable, md.freq_hz);
    }
    if (!close_calls && std::abs(md.damping_ratio) <= kCloseCallDamping)
      st.close_calls += md.lambda.imag() > 0 ? 2 : 1;  // roots, as the count
  }
  for (const Mode& md : res.modes)
    if (!md.excluded && !md.unstable && md.freq_hz < lowest_unstable)
      st.max_stable_freq_hz = std::max(st.max_stable_freq_hz, md.freq_hz);
  st.lowest_unstable_hz = std::isfinite(lowest_unstable) ? lowest_unstable : 0.0;
  res.max_convergence_change = st.max_convergence_change;
  st.check_unstable_modes = check_unstable >= 0 ? check_unstable : st.unstable_modes;
  st.verdict_converged = st.check_unstable_modes == st.unstable_modes;
  st.stable = st.unstable_modes == 0 && st.check_unstable_modes == 0;
  if (!st.stable) st.close_calls = 0;  // reported for stable verdicts (as the count)
  return out;
}

}  // namespace ambsynth
