#include "ambsynth/analysis/modal.h"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <fmt/format.h>

#include <Eigen/SVD>
#include <Eigen/SparseCore>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "ambsynth/core/errors.h"
#include "ambsynth/core/units.h"
#include "ambsynth/linalg/dense_eigen.h"

namespace ambsynth {

using cd = std::complex<double>;
using SparseMatrixC = Eigen::SparseMatrix<cd>;

std::string ToString(Whirl w) {
  switch (w) {
    case Whirl::kForward:
      return "forward";
    case Whirl::kBackward:
      return "backward";
    case Whirl::kMixed:
      return "mixed";
  }
  return "mixed";
}

void FillModalQuantities(Mode* m) {
  const double s = m->lambda.real(), w = std::abs(m->lambda.imag());
  const double mag = std::abs(m->lambda);
  m->freq_hz = w / (2.0 * kPi);
  m->damping_ratio = mag > 0 ? -s / mag : 0.0;
  m->logdec = w > 0 ? -2.0 * kPi * s / w : std::numeric_limits<double>::infinity();
}

Whirl ClassifyWhirl(const Eigen::VectorXcd& v, int nodes) {
  // Forward component of node orbit |X + iY|, backward |X - iY| (see header).
  std::vector<double> fwd(nodes), bwd(nodes);
  double max_size = 0.0;
  for (int n = 0; n < nodes; ++n) {
    cd X = v(kDofPerNode * n + kDofX), Y = v(kDofPerNode * n + kDofY);
    fwd[n] = std::abs(X + cd(0, 1) * Y);
    bwd[n] = std::abs(X - cd(0, 1) * Y);
    max_size = std::max(max_size, fwd[n] + bwd[n]);
  }
  if (max_size == 0.0) return Whirl::kMixed;
  int n_fwd = 0, n_bwd = 0, n_flat = 0;
  for (int n = 0; n < nodes; ++n) {
    const double size = fwd[n] + bwd[n];
    if (size < 1e-3 * max_size) continue;  // node at rest in this mode
    const double d = (fwd[n] - bwd[n]) / size;
    if (d > 1e-4) {
      ++n_fwd;
    } else if (d < -1e-4) {
      ++n_bwd;
    } else {
      ++n_flat;
    }
  }
  if (n_fwd > 0 && n_bwd == 0 && n_flat == 0) return Whirl::kForward;
  if (n_bwd > 0 && n_fwd == 0 && n_flat == 0) return Whirl::kBackward;
  return Whirl::kMixed;
}

double Mac(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b, double rotation_length) {
  cd dot = 0;
  double na = 0, nb = 0;
  const double w2 = rotation_length * rotation_length;
  for (long i = 0; i < a.size(); ++i) {
    const int d = static_cast<int>(i % kDofPerNode);
    const double w = (d == kDofX || d == kDofY) ? 1.0 : w2;
    dot += w * std::conj(a(i)) * b(i);
    na += w * std::norm(a(i));
    nb += w * std::norm(b(i));
  }
  if (na == 0 || nb == 0) return 0.0;
  return std::norm(dot) / (na * nb);
}

double OneNorm(const SparseMatrixD& a) {
  double best = 0.0;
  for (int k = 0; k < a.outerSize(); ++k) {
    double s = 0.0;
    for (SparseMatrixD::InnerIterator it(a, k); it; ++it) s += std::abs(it.value());
    best = std::max(best, s);
  }
  return best;
}

namespace {

SparseMatrixC Quadratic(const SparseMatrixD& M, const SparseMatrixD& D, const SparseMatrixD& K,
                        cd lambda) {
  SparseMatrixC q = M.cast<cd>() * (lambda * lambda) + D.cast<cd>() * lambda + K.cast<cd>();
  q.makeCompressed();
  return q;
}

// Normalises a shape so its largest translational entry is 1 (real).
void NormaliseShape(Eigen::VectorXcd* v) {
  long best = 0;
  double best_abs = -1.0;
  for (long i = 0; i < v->size(); ++i) {
    const int d = static_cast<int>(i % kDofPerNode);
    if (d != kDofX && d != kDofY) continue;
    if (std::abs((*v)(i)) > best_abs) {
      best_abs = std::abs((*v)(i));
      best = i;
    }
  }
  if (best_abs > 0) *v /= (*v)(best);
}

}  // namespace

// The backward error below which an eigenpair counts as refined: rounding
// level for the full quadratic problem (refined pairs reach 1e-17 to 1e-15).
constexpr double kRefinedBackwardError = 1e-12;

// Nonlinear inverse iteration on the full quadratic problem.
struct ModalSolver::Refiner {
  const SparseMatrixD& M;
  SparseMatrixD D;
  const SparseMatrixD& K;  // K + Omega Kc at the speed of the solve
  double nM, nD, nK;

  double BackwardError(cd lambda, const Eigen::VectorXcd& v) const {
    Eigen::VectorXcd r =
        M.cast<cd>() * (lambda * lambda * v) + D.cast<cd>() * (lambda * v) + K.cast<cd>() * v;
    const double denom = (std::norm(lambda) * nM + std::abs(lambda) * nD + nK) * v.lpNorm<1>();
    return denom > 0 ? r.lpNorm<1>() / denom : 0.0;
  }

  // Returns false (and leaves inputs) when the iteration does not converge
  // or wanders off to another eigenvalue.
  bool Refine(cd* lambda, Eigen::VectorXcd* v, int max_it, double* berr) const {
    cd lam = *lambda;
    Eigen::VectorXcd x = *v;
    Eigen::VectorXcd w = x.conjugate() / x.squaredNorm();  // normalisation w^T x = 1
    double best = BackwardError(lam, x);
    cd best_lam = lam;
    Eigen::VectorXcd best_x = x;
    Eigen::UmfPackLU<SparseMatrixC> lu;
    for (int it = 0; it < max_it && best > 1e-15; ++it) {
      SparseMatrixC q = Quadratic(M, D, K, lam);
      lu.compute(q);
      if (lu.info() != Eigen::Success) break;
      Eigen::VectorXcd dq = M.cast<cd>() * (2.0 * lam * x) + D.cast<cd>() * x;
      Eigen::VectorXcd u = lu.solve(dq);
      cd wu = w.transpose() * u;
      if (!std::isfinite(std::abs(wu)) || std::abs(wu) == 0.0) break;
      lam = lam - 1.0 / wu;
      x = u / wu;
      double e = BackwardError(lam, x);
      if (e < best) {
        best = e;
        best_lam = lam;
        best_x = x;
      }
    }
    // Accept only a refinement that stayed with its start: same shape (MAC on
    // all DOFs) and a nearby eigenvalue. Otherwise it found another mode.
    // And only one that converged: a backward error at rounding level.
    const double jump = std::abs(best_lam - *lambda);
    const double mac = std::norm(v->dot(best_x)) / (v->squaredNorm() * best_x.squaredNorm());
    if (mac < 0.8 || jump > 0.05 * std::max(1.0, std::abs(*lambda))) return false;
    if (!(best <= kRefinedBackwardError)) return false;
    *lambda = best_lam;
    *v = best_x;
    *berr = best;
    return true;
  }
};

ModalSolver::ModalSolver(const RotorModel& model, const ModalOptions& options)
    : model_(model), options_(options) {
  Build(model.K(), model.C(), model.Kc());
}

ModalSolver::ModalSolver(const RotorModel& model, const ModalOptions& options,
                         const SparseMatrixD& K_full, const SparseMatrixD& C_full)
    : model_(model), options_(options) {
  Build(K_full, C_full, model.Kc());
}

ModalSolver::ModalSolver(const RotorModel& model, const ModalOptions& options,
                         const SparseMatrixD& K_full, const SparseMatrixD& C_full,
                         const SparseMatrixD& Kc_full)
    : model_(model), options_(options) {
  Build(K_full, C_full, Kc_full);
}

ModalSolver::~ModalSolver() = default;

bool ModalSolver::SparseLowestModes(const SparseMatrixD& Ksym, long* computed, double band_top) {
  using Op = Spectra::SymShiftInvert<double, Eigen::Sparse, Eigen::Sparse>;
  using BOp = Spectra::SparseSymMatProd<double>;
  const long nf = Mf_.rows();
  const long cap = std::min<long>(nf - 1, kSparseModes);
  long nev = std::min<long>(cap, 60);
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  for (;;) {
    Op op(Ksym, Mf_);
    BOp bop(Mf_);
    const long ncv = std::min<long>(nf, std::max<long>(2 * nev + 1, nev + 40));
    Spectra::SymGEigsShiftSolver<Op, BOp, Spectra::GEigsMode::ShiftInvert> eigs(op, bop, nev, ncv,
                                                                                -shift_);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12, Spectra::SortRule::SmallestAlge);
    if (eigs.info() != Spectra::CompInfo::Successful) {
      ok_ = false;
      message_ = fmt::format(
          "modal basis failed: shift-invert Lanczos for the {} lowest modes "
          "did not converge",
          nev);
      return false;
    }
    values = eigs.eigenvalues();
    vectors = eigs.eigenvectors();
    // Enough when the modes reach 5x the band with room for the retention
    // rule's count there (plus the finer levels' quarter): else estimate the
    // count from the density so far (a beam's N(w) ~ sqrt(w), taken as
    // linear to err high) and solve once more.
    const double top = values.maxCoeff();
    long wide = 0, in_band = 0;
    for (long i = 0; i < values.size(); ++i) {
      if (values(i) <= 25.0 * band_top * band_top) ++wide;
      if (values(i) <= band_top * band_top) ++in_band;
    }
    const long retained = std::min<long>(400, std::max(wide, in_band + 4));
    const long needed = std::min<long>(cap, retained + std::max<long>(8, retained / 4) + 4);
    if (nev >= cap ||
        (std::isfinite(band_top) && top > 25.0 * band_top * band_top && nev >= needed))
      break;
    if (!std::isfinite(band_top)) {  // no band: the rule keeps 400
      nev = cap;
      continue;
    }
    const double reach = std::sqrt(std::max(top, 1e-300)) / (5.0 * band_top);  // < 1: short
    const long estimate =
        top > 25.0 * band_top * band_top
            ? needed
            : static_cast<long>(std::ceil(1.25 * static_cast<double>(nev) / std::max(reach, 0.05)));
    nev = std::min(cap, std::max({nev + 20, needed, estimate}));
  }
  std::vector<long> order(static_cast<size_t>(values.size()));
  std::iota(order.begin(), order.end(), 0L);
  std::sort(order.begin(), order.end(), [&](long a, long b) { return values(a) < values(b); });
  omega2_.resize(nev);
  phi_.resize(nf, nev);
  for (long k = 0; k < nev; ++k) {
    const Eigen::VectorXd v = vectors.col(order[static_cast<size_t>(k)]);
    const double vmv = v.dot(Mf_ * v);
    phi_.col(k) = v / std::sqrt(vmv);
    omega2_(k) = v.dot(Ksym * v) / vmv;  // the Rayleigh quotient, O(eps) relative
  }
  *computed = nev;
  return true;
}

void ModalSolver::Build(const SparseMatrixD& K_full, const SparseMatrixD& C_full,
                        const SparseMatrixD& Kc_full) {
  {
    double sum = 0.0;
    int count = 0;
    const auto& ni = model_.node_info();
    for (size_t i = 1; i < ni.size(); ++i)
      if (ni[i].body == ni[i - 1].body && ni[i].z != ni[i - 1].z) {
        sum += std::abs(ni[i].z - ni[i - 1].z);
        ++count;
      }
    mac_length_ = count > 0 ? sum / count : 1.0;
  }
  Mf_ = model_.Restrict(model_.M());
  Kf_ = model_.Restrict(K_full);
  Cf_ = model_.Restrict(C_full);
  Gf_ = model_.Restrict(model_.G());
  // Kcf_ stays empty without circulatory entries: such models skip the extra
  // terms and their results stay bit-identical.
  if (Kc_full.nonZeros() > 0) Kcf_ = model_.Restrict(Kc_full);
  norm_M_ = OneNorm(Mf_);
  norm_K_ = OneNorm(Kf_);
  norm_C_ = OneNorm(Cf_);
  norm_G_ = OneNorm(Gf_);
  const long nf = Mf_.rows();
  AMB_CHECK(nf > 0, "model has no free DOFs");

  // Inverse pencil M phi = mu (K + sigma M) phi; raise sigma until K + sigma M
  // is positive definite (K may be indefinite with negative stiffnesses).
  // The basis is that of the symmetric part of K; a non-symmetric remainder
  // (cross-coupled bearing stiffness) is projected like C and G.
  const SparseMatrixD Kt = SparseMatrixD(Kf_.transpose());
  const SparseMatrixD Ksym = 0.5 * (Kf_ + Kt);
  const SparseMatrixD Kskew = 0.5 * (Kf_ - Kt);
  const double base_shift = options_.shift > 0 ? options_.shift : std::pow(2.0 * kPi * 10.0, 2);
  shift_ = base_shift;
  const double band_top = options_.max_frequency_hz > 0 ? 2.0 * kPi * options_.max_frequency_hz
                                                        : std::numeric_limits<double>::infinity();
  long computed = nf;  // basis modes at hand (all of them on the dense path)
  if (nf > kSparseModalDofs) {
    // Large models: the lowest modes only, by shift-invert Lanczos on the
    // sparse pencil (Spectra; sparse LU of K - sigma M at sigma = -shift,
    // below every mode), as many as the retention rule below and the finer
    // levels can ask for (modes up to 30x the band, at most kSparseModes).
    if (!SparseLowestModes(Ksym, &computed, band_top)) return;
  } else {
    const Eigen::MatrixXd Md = Eigen::MatrixXd(Mf_);
    const Eigen::MatrixXd Kd = Eigen::MatrixXd(Ksym);
    SymmetricEigenResult eig;
    for (int attempt = 0; attempt < 40; ++attempt) {
      Eigen::MatrixXd Ks = Kd + shift_ * Md;
      eig = SymmetricGeneralizedEigen(Md, Ks);
      if (eig.info == 0) break;
      shift_ *= 4.0;
    }
    if (eig.info != 0) {
      ok_ = false;
      message_ = fmt::format("modal basis failed (LAPACK dsygvd info {}): is M positive definite?",
                             eig.info);
      return;
    }
    // mu ascending -> omega^2 descending; reverse to ascending frequency.
    omega2_.resize(nf);
    phi_.resize(nf, nf);
    const double mu_max = eig.values(nf - 1);
    for (long k = 0; k < nf; ++k) {
      const long src = nf - 1 - k;
      const double mu = eig.values(src);
      const Eigen::VectorXd v = eig.vectors.col(src);
      const double vmv = v.dot(Mf_ * v);
      phi_.col(k) = v / std::sqrt(vmv);
      if (mu > 1e-8 * mu_max) {
        // Accurate for the low modes: relative error ~ eps * mu_max / mu.
        omega2_(k) = 1.0 / mu - shift_;
      } else {
        // Modes far above the shift lose digits in mu; their Rayleigh quotient
        // is accurate to O(eps) relative there.
        omega2_(k) = v.dot(Ksym * v) / vmv;
      }
    }
  }

  // Rigid-body modes: the Cholesky factor of K + sigma M leaves them an
  // omega^2 of rounding size (up to eps omega_max^2 / sigma relative to
  // sigma). Below 1e-6 sigma (0.01 Hz for the default shift) omega^2 is set to
  // zero, so that the reduced problem keeps exact rigid-body modes.
  const double zero2 = 1e-6 * base_shift;
  for (long k = 0; k < computed; ++k)
    if (std::abs(omega2_(k)) <= zero2) omega2_(k) = 0.0;

  // Retained modes.
  const double band_w = band_top;
  const long nb = computed;  // the basis modes at hand
  int in_band = 0;
  for (long k = 0; k < nb; ++k)
    if (omega2_(k) <= band_w * band_w) ++in_band;
  if (options_.modes > 0) {
    n_ = static_cast<int>(std::min<long>(options_.modes, nb));
  } else if (std::isinf(band_w)) {
    n_ = static_cast<int>(std::min<long>(nb, 400));
  } else {
    // All modes up to 5x the band, and at least 4 beyond the band if they lie
    // below 30x the band (modes far above only worsen the scaling).
    int wide = 0, far = 0;
    for (long k = 0; k < nb; ++k) {
      if (omega2_(k) <= 25.0 * band_w * band_w) ++wide;
      if (omega2_(k) <= 900.0 * band_w * band_w) ++far;
    }
    n_ = static_cast<int>(
        std::min<long>({nb, 400L, std::max<long>(wide, std::min(in_band + 4, far))}));
    n_ = std::max(n_, std::min(in_band, static_cast<int>(nb)));
  }
  // The largest level Solve enlarges to when an eigenpair fails to refine.
  n_max_ = static_cast<int>(
      std::min<long>(nb, std::max<long>(n_, std::min<long>(400, std::max(4 * n_, n_ + 24)))));
  if (options_.check_modes > 0) {
    n_check_ = std::min(options_.check_modes, n_);
  } else {
    n_check_ = std::max(std::min(n_, in_band + 2), (2 * n_ + 2) / 3);
  }
  const Eigen::MatrixXd P = phi_.leftCols(n_);
  Cr_ = P.transpose() * (Cf_ * P);
  Kr_ = P.transpose() * (Kskew * P);
  for (int k = 0; k < n_; ++k) Kr_(k, k) += omega2_(k);
  Gr_ = P.transpose() * (Gf_ * P);
  if (Kcf_.size() > 0) Kcr_ = P.transpose() * (Kcf_ * P);
}

Eigen::VectorXcd ModalSolver::ReducedEigenvalues(double omega, int m) const {
  return GeneralEigen(ReducedMatrix(omega, m, nullptr), false).values;
}

// The reduced first-order matrix with the first m basis modes and its state
// scaling S = diag(omega_k). Levels up to n_ use the projections made once
// (Build); a larger level, taken only when an eigenpair failed to refine,
// projects on the fly.
Eigen::MatrixXd ModalSolver::ReducedMatrix(double omega, int m, Eigen::VectorXd* S_out) const {
  Eigen::MatrixXd Kr, Cr, Gr, Kcr;
  const Eigen::MatrixXd* K = &Kr_;
  const Eigen::MatrixXd* C = &Cr_;
  const Eigen::MatrixXd* G = &Gr_;
  const Eigen::MatrixXd* Kc = &Kcr_;
  if (m > n_) {
    const Eigen::MatrixXd P = phi_.leftCols(m);
    const SparseMatrixD Kt = SparseMatrixD(Kf_.transpose());
    const SparseMatrixD Kskew = 0.5 * (Kf_ - Kt);
    Cr = P.transpose() * (Cf_ * P);
    Kr = P.transpose() * (Kskew * P);
    for (int k = 0; k < m; ++k) Kr(k, k) += omega2_(k);
    Gr = P.transpose() * (Gf_ * P);
    if (Kcf_.size() > 0) Kcr = P.transpose() * (Kcf_ * P);
    K = &Kr;
    C = &Cr;
    G = &Gr;
    Kc = &Kcr;
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  Eigen::VectorXd S(m);
  for (int k = 0; k < m; ++k) {
    S(k) = std::sqrt(std::max(std::abs(omega2_(k)), shift_));
    A(k, m + k) = S(k);
  }
  if (Kc->size() > 0) {
    A.bottomLeftCorner(m, m) =
        -(K->topLeftCorner(m, m) + omega * Kc->topLeftCorner(m, m)) * S.cwiseInverse().asDiagonal();
  } else {
    A.bottomLeftCorner(m, m) = -K->topLeftCorner(m, m) * S.cwiseInverse().asDiagonal();
  }
  A.bottomRightCorner(m, m) = -(C->topLeftCorner(m, m) + omega * G->topLeftCorner(m, m));
  if (S_out) *S_out = S;
  return A;
}

ModalResult ModalSolver::Solve(double omega) const {
  ModalResult res;
  res.speed = omega;
  res.retained_modes = n_;
  res.check_modes = n_check_;
  if (!ok_) {
    res.ok = false;
    res.message = message_;
    return res;
  }
  const double band_w = options_.max_frequency_hz > 0 ? 2.0 * kPi * options_.max_frequency_hz
                                                      : std::numeric_limits<double>::infinity();
  SparseMatrixD K_speed;  // K + Omega Kc, only when there is a Kc
  if (Kcf_.size() > 0) K_speed = Kf_ + omega * Kcf_;
  const SparseMatrixD& Kw = Kcf_.size() > 0 ? K_speed : Kf_;
  const double norm_Kw = Kcf_.size() > 0 ? OneNorm(K_speed) : norm_K_;
  Refiner refiner{Mf_,    Cf_ + omega * Gf_, Kw, norm_M_, norm_C_ + std::abs(omega) * norm_G_,
                  norm_Kw};

  // Levels: n_ modes, then, while a candidate eigenpair fails to refine on the
  // full model or a heavily damped estimate is not resolved by the basis,
  // twice as many (up to n_max_). Candidates are the reduced eigenvalues up to
  // kCandidateMargin times the band, and heavily damped ones (damping ratio
  // kHeavyDamping or more) up to three times the band: such a mode's reduced
  // estimate can lie well above its true damped frequency when the basis does
  // not reach twice its |lambda|. A mode is reported when its refined
  // eigenvalue lies in the band; a candidate of the last level that does not
  // refine is refused (ModalResult::refused), never reported as a mode.
  constexpr double kCandidateMargin = 1.5;
  constexpr double kHeavyDamping = 0.3;  // damping ratio of a "heavily damped" estimate
  // The band is on the damped frequency and, for overdamped modes, on |lambda|:
  // a mode decaying within a tenth of a band period (|lambda| above 10 times
  // the band; e.g. the internal-damping modes of high FE modes, which appear at
  // the spin frequency with decay rates of 1e7 1/s and more) is not a mode of
  // the band.
  constexpr double kMagnitudeBand = 10.0;
  int m = n_;
  Eigen::VectorXcd coarse;  // eigenvalues of the coarser level (convergence check)
  if (n_check_ < n_) coarse = ReducedEigenvalues(omega, n_check_);
  std::vector<Mode> modes, refused;
  std::vector<cd> starts;  // the reduced eigenvalue each mode refined from
  std::vector<Eigen::VectorXcd> zero_shapes;
  Eigen::MatrixXd P;
  Eigen::VectorXd S;
  for (;;) {
    const Eigen::MatrixXd A = ReducedMatrix(omega, m, &S);
    GeneralEigenResult eig = GeneralEigen(A, true);
    if (eig.info != 0) {
      res.ok = false;
      res.message = fmt::format("reduced eigenproblem failed (LAPACK dgeevx info {})", eig.info);
      return res;
    }
    P = phi_.leftCols(m);
    modes.clear();
    starts.clear();
    refused.clear();
    zero_shapes.clear();
    // Rigid-body (zero) eigenvalues form Jordan blocks that rounding splits
    // into +-delta, real or imaginary, delta ~ sqrt(eps ||A||). Below
    // `zero_tol` an eigenvalue is zero; each independent zero shape is
    // reported once, with lambda = 0 exactly.
    const double zero_tol =
        1e-6 * std::sqrt(shift_) +
        100.0 * std::sqrt(std::numeric_limits<double>::epsilon() * S.maxCoeff());
    bool failed = false, unresolved = false;
    const double top_w = std::sqrt(std::max(omega2_(m - 1), shift_));
    for (int j = 0; j < 2 * m; ++j) {
      const cd lam = eig.values(j);
      if (std::abs(lam) < zero_tol) {
        zero_shapes.push_back(eig.vectors.col(j).head(m).cwiseQuotient(S.cast<cd>()));
        continue;
      }
      if (lam.imag() < 0.0) continue;
      if (std::abs(lam) > kCandidateMargin * kMagnitudeBand * band_w) continue;
      const bool heavy = -lam.real() >= kHeavyDamping * std::abs(lam) && lam.imag() <= 3.0 * band_w;
      if (!heavy && lam.imag() > kCandidateMargin * band_w) continue;
      if (!heavy && lam.imag() == 0.0 && std::abs(lam) > kCandidateMargin * band_w) continue;
      // A heavily damped estimate whose |lambda| reaches the upper half of the
      // basis is not resolved by it: its true damped frequency may lie in the
      // band although the estimate does not.
      if (heavy && std::abs(lam) > 0.5 * top_w && std::abs(lam) <= kMagnitudeBand * band_w)
        unresolved = true;
      Mode mode;
      mode.lambda = lam;
      const Eigen::VectorXcd y = eig.vectors.col(j).head(m).cwiseQuotient(S.cast<cd>());
      Eigen::VectorXcd v = P.cast<cd>() * y;
      mode.backward_error = refiner.BackwardError(lam, v);
      if (options_.refine) {
        double berr = mode.backward_error;
        mode.refined = refiner.Refine(&mode.lambda, &v, options_.max_refine_iterations, &berr);
        if (mode.refined) mode.backward_error = berr;
      }
      if (coarse.size() > 0) {
        double best = std::numeric_limits<double>::infinity();
        for (long i = 0; i < coarse.size(); ++i) best = std::min(best, std::abs(coarse(i) - lam));
        mode.convergence_change = best / std::max(std::abs(lam), 1e-300);
      }
      mode.shape = model_.Expand(v);
      if (options_.refine && !mode.refined) {
        failed = true;
        if (lam.imag() <= band_w && (lam.imag() > 0.0 || std::abs(lam) <= band_w) &&
            std::abs(lam) <= kMagnitudeBand * band_w)
          refused.push_back(std::move(mode));
        continue;
      }
      // In the band by the refined eigenvalue (the reduced one only without
      // refinement).
      const cd fin = mode.lambda;
      if (fin.imag() > band_w || (fin.imag() == 0.0 && std::abs(fin) > band_w) ||
          std::abs(fin) > kMagnitudeBand * band_w)
        continue;
      modes.push_back(std::move(mode));
      starts.push_back(lam);
    }
    if (!(failed || unresolved) || m >= n_max_) break;
    coarse = eig.values;  // this level becomes the check of the next
    res.check_modes = m;
    m = std::min(2 * m, n_max_);
  }
  res.retained_modes = m;
  // Two distinct reduced eigenvalues refined onto one eigenpair (a spurious
  // one drawn to its neighbour): keep the better. The members of a double
  // eigenvalue start together and stay (their shapes span its eigenspace).
  for (size_t i = 0; i < modes.size(); ++i)
    for (size_t k = i + 1; k < modes.size();) {
      const double scale = std::abs(modes[i].lambda);
      if (std::abs(modes[i].lambda - modes[k].lambda) <= 1e-8 * scale &&
          std::abs(starts[i] - starts[k]) > 1e-6 * scale &&
          Mac(modes[i].shape, modes[k].shape, mac_length_) > 0.9) {
        if (modes[k].backward_error < modes[i].backward_error) {
          std::swap(modes[i], modes[k]);
          std::swap(starts[i], starts[k]);
        }
        modes.erase(modes.begin() + static_cast<long>(k));
        starts.erase(starts.begin() + static_cast<long>(k));
      } else {
        ++k;
      }
    }
  res.modes = std::move(modes);
  for (Mode& r : refused) {
    NormaliseShape(&r.shape);
    FillModalQuantities(&r);
  }
  res.refused = std::move(refused);
  if (!zero_shapes.empty()) {
    Eigen::MatrixXcd Y(m, static_cast<long>(zero_shapes.size()));
    for (size_t k = 0; k < zero_shapes.size(); ++k)
      Y.col(static_cast<long>(k)) = zero_shapes[k] / zero_shapes[k].norm();
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(Y, Eigen::ComputeThinU);
    const auto& sv = svd.singularValues();
    for (long k = 0; k < sv.size(); ++k) {
      if (sv(k) < 1e-6 * sv(0)) break;
      Mode mode;
      mode.lambda = 0.0;
      Eigen::VectorXcd v = P.cast<cd>() * svd.matrixU().col(k);
      mode.backward_error = refiner.BackwardError(0.0, v);
      mode.refined = true;  // exact: K v = 0 to rounding
      mode.shape = model_.Expand(v);
      res.modes.push_back(std::move(mode));
    }
  }
  std::sort(res.modes.begin(), res.modes.end(), [](const Mode& a, const Mode& b) {
    if (a.lambda.imag() != b.lambda.imag()) return a.lambda.imag() < b.lambda.imag();
    return a.lambda.real() < b.lambda.real();
  });

  // Split (near-)double eigenvalues into forward and backward members: in the
  // 2-D eigenspace, extremise the whirl form W(v) = sum_n -4 Im(conj(X_n) Y_n)
  // relative to sum_n |X_n|^2 + |Y_n|^2.
  const int nodes = model_.nodes();
  for (size_t i = 0; i + 1 < res.modes.size(); ++i) {
    Mode& a = res.modes[i];
    Mode& b = res.modes[i + 1];
    if (std::abs(a.lambda - b.lambda) > 1e-6 * std::max(std::abs(a.lambda), 1e-300)) continue;
    if (a.lambda.imag() <= 0) continue;
    Eigen::Matrix2cd W = Eigen::Matrix2cd::Zero(), B = Eigen::Matrix2cd::Zero();
    const Eigen::VectorXcd* vs[2] = {&a.shape, &b.shape};
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) {
        cd w = 0, nb = 0;
        for (int n = 0; n < nodes; ++n) {
          cd xr = (*vs[r])(kDofPerNode * n), yr = (*vs[r])(kDofPerNode * n + 1);
          cd xc = (*vs[c])(kDofPerNode * n), yc = (*vs[c])(kDofPerNode * n + 1);
          w += cd(0, 2) * (std::conj(xr) * yc - std::conj(yr) * xc);
          nb += std::conj(xr) * xc + std::conj(yr) * yc;
        }
        W(r, c) = w;
        B(r, c) = nb;
      }
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2cd> ge(W, B);
    if (ge.info() != Eigen::Success) continue;
    // Column 0: most backward, column 1: most forward.
    Eigen::VectorXcd back = ge.eigenvectors()(0, 0) * a.shape + ge.eigenvectors()(1, 0) * b.shape;
    Eigen::VectorXcd fwd = ge.eigenvectors()(0, 1) * a.shape + ge.eigenvectors()(1, 1) * b.shape;
    a.shape = back;
    b.shape = fwd;
    a.backward_error = refiner.BackwardError(a.lambda, model_.RestrictVector(a.shape));
    b.backward_error = refiner.BackwardError(b.lambda, model_.RestrictVector(b.shape));
    ++i;
  }

  for (Mode& mode : res.modes) {
    NormaliseShape(&mode.shape);
    FillModalQuantities(&mode);
    mode.whirl = ClassifyWhirl(mode.shape, nodes);
    res.max_backward_error = std::max(res.max_backward_error, mode.backward_error);
    if (std::isfinite(mode.convergence_change)) {
      res.max_convergence_change = std::max(res.max_convergence_change, mode.convergence_change);
      if (!mode.refined)
        res.max_unrefined_convergence_change =
            std::max(res.max_unrefined_convergence_change, mode.convergence_change);
    }
    if (!mode.refined) ++res.unrefined;
  }
  return res;
}

}  // namespace ambsynth
