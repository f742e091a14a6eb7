#include "ambsynth/analysis/closed_loop_modal.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ambsynth/linalg/dense_eigen.h"

namespace ambsynth {

namespace {
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
using cd = std::complex<double>;
}  // namespace

double DefaultStabilityBandHz(const std::vector<ControllerSpec>& controllers) {
  double corner = 0.0, other = 0.0;
  for (const auto& c : controllers) {
    if (c.tau_p > 0) corner = std::max(corner, 1.0 / (kTwoPi * c.tau_p));
    if (c.tau_d > 0) corner = std::max(corner, 1.0 / (kTwoPi * c.tau_d));
    if (c.lowpass > 0) corner = std::max(corner, c.lowpass / kTwoPi);
    for (const auto& l : c.leads)
      other =
          std::max(other, (l.centre > 0 ? l.centre * std::sqrt(l.gain) : std::abs(l.p0)) / kTwoPi);
    for (const auto& n : c.notches)
      if (!n.tracking) other = std::max(other, n.centre / kTwoPi);
  }
  if (corner > 0) return 2.0 * corner;
  if (other > 0) return 2.0 * other;
  return 1000.0;
}

struct ClosedLoopModalSolver::Eig {
  GeneralEigenResult e;
  Eigen::MatrixXd A;
  int m = 0, nw = 0, states = 0;
  std::vector<SignalInfo> w_states;
};

ClosedLoopBasis ComputeClosedLoopBasis(const RotorModel& model, const SparseMatrixD& basis_K,
                                       const ClosedLoopModalOptions& options, double band_hz) {
  ClosedLoopBasis b;
  b.band_hz = band_hz;
  ModalOptions mo;
  mo.max_frequency_hz = band_hz;
  mo.modes = options.modes;
  mo.check_modes = options.check_modes;
  mo.shift = options.shift;
  mo.refine = false;
  ModalSolver basis(model, mo, basis_K, model.C());
  if (!basis.ok()) {
    b.ok = false;
    b.message = basis.message();
    return b;
  }
  b.n = basis.retained_modes();
  b.n_check = basis.check_modes();
  b.mac_length = basis.mac_length();
  b.phi = basis.basis().leftCols(b.n);
  const double floor = mo.shift > 0 ? mo.shift : std::pow(kTwoPi * 10.0, 2);
  b.scale.resize(b.n);
  for (int k = 0; k < b.n; ++k) b.scale(k) = std::sqrt(std::max(basis.basis_omega2()(k), floor));
  return b;
}

ClosedLoopModalSolver::ClosedLoopModalSolver(const RotorModel& model, ClosedLoopDefinition def,
                                             const SparseMatrixD& basis_K,
                                             const ClosedLoopModalOptions& options)
    : model_(model), def_(std::move(def)), options_(options) {
  const double band =
      options_.band_hz > 0 ? options_.band_hz : DefaultStabilityBandHz(def_.controllers);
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

Eigen::MatrixXd ClosedLoopModalSolver::Reduce(const ClosedLoopBlocks& b, int m,
                                              Eigen::MatrixXd* Bout, Eigen::MatrixXd* Cout,
                                              Eigen::MatrixXd* Dout, Eigen::MatrixXd* Tout) const {
  if (m <= 0 || m > n_) m = n_;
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

ClosedLoopModalSolver::Eig ClosedLoopModalSolver::SolveLevel(const ClosedLoopBlocks& b, int m,
                                                             bool vectors) const {
  Eig r;
  r.m = m;
  r.A = Reduce(b, m);
  r.nw = b.nw();
  r.states = b.states();
  r.w_states = b.w_states;
  r.e = GeneralEigen(r.A, vectors, vectors);
  return r;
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
  const ClosedLoopBlocks loop = AssembleClosedLoop(def_, omega);
  const Eig fine = SolveLevel(loop, n_, true);
  out.states = fine.states;
  out.reduced_states = static_cast<int>(fine.A.rows());
  if (fine.e.info != 0) {
    res.ok = false;
    res.message = fmt::format("dgeevx failed (info {})", fine.e.info);
    return out;
  }
  Eigen::VectorXcd coarse;
  if (n_check_ > 0 && n_check_ < n_) {
    const Eig c = SolveLevel(loop, n_check_, false);
    if (c.e.info == 0) coarse = c.e.values;
  }
  const int m = fine.m, nw = fine.nw;
  const double normA = fine.A.cwiseAbs().colwise().sum().maxCoeff();
  const int nodes = model_.nodes();
  const double band = band_hz_;
  const double tol = options_.unstable_tolerance;

  // All modes (imag >= 0) for the highest-stable-frequency metric.
  double lowest_unstable = std::numeric_limits<double>::infinity();
  for (int k = 0; k < fine.e.values.size(); ++k) {
    const cd l = fine.e.values(k);
    if (l.imag() < 0) continue;
    if (l.real() > tol * std::abs(l))
      lowest_unstable = std::min(lowest_unstable, l.imag() / kTwoPi);
  }
  int above = 0;
  double lowest_above = 0.0;
  for (int k = 0; k < fine.e.values.size(); ++k) {
    const cd l = fine.e.values(k);
    const double f = l.imag() / kTwoPi;
    if (l.imag() < 0 || f <= band_hz_) continue;
    if (l.real() > tol * std::abs(l)) {
      ++above;
      lowest_above = above == 1 ? f : std::min(lowest_above, f);
    }
  }
  out.stability.unstable_above_band = above;
  out.stability.lowest_unstable_above_band_hz = lowest_above;
  double max_stable = 0.0;
  for (int k = 0; k < fine.e.values.size(); ++k) {
    const cd l = fine.e.values(k);
    if (l.imag() < 0) continue;
    const double f = l.imag() / kTwoPi;
    if (l.real() <= tol * std::abs(l) && f < lowest_unstable) max_stable = std::max(max_stable, f);
  }

  StabilityMetrics& st = out.stability;
  st.spectral_abscissa = -std::numeric_limits<double>::infinity();
  st.min_damping_ratio = std::numeric_limits<double>::infinity();
  st.min_logdec = std::numeric_limits<double>::infinity();
  st.max_stable_freq_hz = max_stable;
  for (int k = 0; k < fine.e.values.size(); ++k) {
    const cd l = fine.e.values(k);
    if (l.imag() < 0 || l.imag() / kTwoPi > band) continue;
    Mode md;
    md.lambda = l;
    FillModalQuantities(&md);
    // Participation.
    const Eigen::VectorXcd& rv = fine.e.vectors.col(k);
    const Eigen::VectorXcd& lv = fine.e.left_vectors.col(k);
    Eigen::VectorXd p(rv.size());
    for (int i = 0; i < rv.size(); ++i) p(i) = std::abs(std::conj(lv(i)) * rv(i));
    const double total = p.sum();
    const double structural = total > 0 ? p.head(2 * m).sum() / total : 1.0;
    md.structure_participation = structural;
    if (structural < 0.5 && nw > 0) {
      // Block with the largest share.
      std::vector<std::pair<std::string, double>> blocks;
      for (int i = 0; i < nw; ++i) {
        const std::string& blk = fine.w_states[i].block;
        auto it = std::find_if(blocks.begin(), blocks.end(),
                               [&](const auto& x) { return x.first == blk; });
        if (it == blocks.end())
          blocks.emplace_back(blk, p(2 * m + i));
        else
          it->second += p(2 * m + i);
      }
      md.label = std::max_element(blocks.begin(), blocks.end(), [](const auto& a, const auto& b2) {
                   return a.second < b2.second;
                 })->first;
    }
    // Structural shape on the full DOFs.
    Eigen::VectorXcd eta = rv.head(m).cwiseQuotient(scale_->head(m).cast<cd>());
    Eigen::VectorXcd q = phi_->leftCols(m).cast<cd>() * eta;
    Eigen::VectorXcd full = model_.Expand(q);
    double big = 0.0;
    int at = 0;
    for (int n = 0; n < nodes; ++n)
      for (int a = 0; a < 2; ++a)
        if (std::abs(full(4 * n + a)) > big) {
          big = std::abs(full(4 * n + a));
          at = 4 * n + a;
        }
    if (big > 0) full *= std::conj(full(at)) / (big * big);
    md.shape = full;
    md.whirl = ClassifyWhirl(full, nodes);
    // Backward error of the reduced eigenpair.
    const Eigen::VectorXcd resid = fine.A.cast<cd>() * rv - l * rv;
    md.backward_error = resid.norm() / (normA * rv.norm());
    if (coarse.size() > 0) {
      double best = std::numeric_limits<double>::infinity();
      for (int i = 0; i < coarse.size(); ++i) best = std::min(best, std::abs(coarse(i) - l));
      md.convergence_change = best / std::max(std::abs(l), 1e-300);
    } else {
      md.convergence_change = std::nan("");
    }
    res.modes.push_back(md);
    st.spectral_abscissa = std::max(st.spectral_abscissa, l.real());
    if (l.real() > tol * std::abs(l)) st.stable = false;
    // Real eigenvalues count too (damping ratio -1 for a positive one: the
    // rigid-body instability of an unsupported rotor).
    st.min_damping_ratio = std::min(st.min_damping_ratio, md.damping_ratio);
    if (l.imag() > 0) st.min_logdec = std::min(st.min_logdec, md.logdec);
    if (std::isfinite(md.convergence_change))
      res.max_convergence_change = std::max(res.max_convergence_change, md.convergence_change);
    res.max_backward_error = std::max(res.max_backward_error, md.backward_error);
  }
  std::sort(res.modes.begin(), res.modes.end(), [](const Mode& a, const Mode& b2) {
    if (a.freq_hz != b2.freq_hz) return a.freq_hz < b2.freq_hz;
    return a.lambda.real() < b2.lambda.real();
  });
  return out;
}

}  // namespace ambsynth
