#include "ambsynth/analysis/stability_count.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <mutex>
#include <unordered_map>

#include "ambsynth/control/controller.h"
#include "ambsynth/control/digital.h"
#include "ambsynth/core/units.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/system/closed_loop.h"

namespace ambsynth {
namespace {

using cd = std::complex<double>;
constexpr int kTop = 60;  // contour parameters are integers at 2^-60
constexpr std::uint64_t kOne = std::uint64_t{1} << kTop;
constexpr int kMaxAxes = 8;
constexpr int kMaxBlock = 16;  // states of one controller block

// 1 / d without the library's overflow-guarded complex division (the
// operands here are finite and far from the double range's ends).
inline cd Inv(cd d) {
  const double s = 1.0 / (d.real() * d.real() + d.imag() * d.imag());
  return {d.real() * s, -d.imag() * s};
}

// det(M) and tr(M^-1 P) of n x n matrices (n <= kMaxAxes, column-major
// arrays), by Gaussian elimination with partial pivoting on [M | P].
void DetAndTrace(int n, cd* M, cd* P, cd* det, cd* trace) {
  cd d = 1.0;
  for (int k = 0; k < n; ++k) {
    int piv = k;
    double best = std::norm(M[k + n * k]);
    for (int i = k + 1; i < n; ++i)
      if (std::norm(M[i + n * k]) > best) {
        best = std::norm(M[i + n * k]);
        piv = i;
      }
    if (piv != k) {
      for (int j = 0; j < n; ++j) {
        std::swap(M[k + n * j], M[piv + n * j]);
        std::swap(P[k + n * j], P[piv + n * j]);
      }
      d = -d;
    }
    const cd pk = M[k + n * k];
    d *= pk;
    if (best == 0.0) {
      *det = 0.0;
      *trace = cd(std::numeric_limits<double>::infinity(), 0.0);
      return;
    }
    const cd ip = Inv(pk);
    for (int i = k + 1; i < n; ++i) {
      const cd l = M[i + n * k] * ip;
      if (l == 0.0) continue;
      for (int j = k + 1; j < n; ++j) M[i + n * j] -= l * M[k + n * j];
      for (int j = 0; j < n; ++j) P[i + n * j] -= l * P[k + n * j];
    }
  }
  // Back substitution of U X = P; only the diagonal of X is needed, but X's
  // rows below feed those above: solve column by column.
  cd tr = 0.0;
  cd x[kMaxAxes];
  for (int j = 0; j < n; ++j) {
    for (int i = n - 1; i >= 0; --i) {
      cd v = P[i + n * j];
      for (int c = i + 1; c < n; ++c) v -= M[i + n * c] * x[c];
      x[i] = v * Inv(M[i + n * i]);
    }
    tr += x[j];
  }
  *det = d;
  *trace = tr;
}

// One SISO block: G(x) = C (x I - A)^-1 B + D and G'(x).
struct Block {
  int n = 0;
  Eigen::MatrixXcd A;
  Eigen::VectorXcd B;
  Eigen::RowVectorXcd C;
  double D = 0.0;
  cd a1 = 0.0, cb1 = 0.0;  // n == 1
  cd a[4], b[2], c[2];     // n == 2
  bool diagonal = false;
  std::vector<cd> da, dr;  // diagonal: poles and residues
  bool poly = false;
  std::vector<double> den, num;  // poly: monic det(x I - A) and C adj(x I - A) B + D den, x^0 first

  explicit Block(const StateSpace& g)
      : n(g.states()),
        A(g.A.cast<cd>()),
        B(g.B.col(0).cast<cd>()),
        C(g.C.row(0).cast<cd>()),
        D(g.D(0, 0)) {
    if (n == 1) {
      a1 = g.A(0, 0);
      cb1 = g.C(0, 0) * g.B(0, 0);
    }
    if (n == 2) {
      a[0] = g.A(0, 0), a[1] = g.A(0, 1), a[2] = g.A(1, 0), a[3] = g.A(1, 1);
      b[0] = g.B(0, 0), b[1] = g.B(1, 0), c[0] = g.C(0, 0), c[1] = g.C(0, 1);
    }
    // A diagonal A (parallel first-order terms, the P + I + D block): the sum
    // of its terms, C_i B_i / (x - A_ii).
    diagonal = n > 2 && g.A.isDiagonal(0.0);
    if (diagonal)
      for (int i = 0; i < n; ++i) {
        da.push_back(g.A(i, i));
        dr.push_back(g.C(0, i) * g.B(i, 0));
      }
    if (!diagonal && n > 2) Polynomials(g);
  }
  // Any other block as num / den (Faddeev-LeVerrier: exact for defective A,
  // e.g. the digital P + I + D in companion form with a repeated roll-off),
  // kept only when it reproduces the direct evaluation to 1e-10 at test
  // points on and around the unit circle and the block's poles.
  void Polynomials(const StateSpace& g) {
    const Eigen::MatrixXd& Ar = g.A;
    std::vector<double> cf(static_cast<size_t>(n) + 1, 0.0);  // det = sum c_k x^k, c_n = 1
    cf[static_cast<size_t>(n)] = 1.0;
    std::vector<double> nm(static_cast<size_t>(n) + 1, 0.0);
    Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);  // M_1
    for (int k = 1; k <= n; ++k) {
      nm[static_cast<size_t>(n - k)] = (g.C.row(0) * M * g.B.col(0))(0, 0);
      const Eigen::MatrixXd AM = Ar * M;
      cf[static_cast<size_t>(n - k)] = -AM.trace() / k;
      M = AM + cf[static_cast<size_t>(n - k)] * Eigen::MatrixXd::Identity(n, n);
    }
    for (int k = 0; k <= n; ++k) nm[static_cast<size_t>(k)] += D * cf[static_cast<size_t>(k)];
    den = cf;
    num = nm;
    double radius = 1.0;
    for (int i = 0; i < n; ++i) radius = std::max(radius, Ar.row(i).cwiseAbs().sum());
    for (const double r : {1.0, 0.999, 1.001, 0.3 * radius, 3.0 * radius})
      for (const double phi : {1e-5, 1e-3, 0.05, 0.7, 1.9, 3.0}) {
        const cd x = std::polar(r, phi);
        cd g0, dg0, g1, dg1;
        EvalGeneral(x, &g0, &dg0);
        if (!EvalPoly(x, &g1, &dg1)) continue;  // near a pole: the direct path anyway
        if (!(std::abs(g1 - g0) <= 1e-10 * std::abs(g0) + 1e-300) ||
            !(std::abs(dg1 - dg0) <= 1e-10 * std::abs(dg0) + 1e-300)) {
          den.clear();
          num.clear();
          return;
        }
      }
    poly = true;
  }
  // False (nothing written) where det(x I - A) is ill-conditioned, near a
  // pole (sum |c_k| |x|^k > 1e4 |det|: the rounding of the sum would show).
  bool EvalPoly(cd x, cd* g, cd* dg) const {
    cd d = 0.0, dd = 0.0, u = 0.0, du = 0.0;
    double ad = 0.0;
    const double ax = std::abs(x);
    for (size_t k = den.size(); k-- > 0;) {
      dd = dd * x + d;
      d = d * x + den[k];
      ad = ad * ax + std::abs(den[k]);
      du = du * x + u;
      u = u * x + num[k];
    }
    if (!(ad <= 1e4 * std::abs(d))) return false;
    const cd id = Inv(d);
    *g = u * id;
    *dg = (du * d - u * dd) * id * id;
    return true;
  }
  void Eval(cd x, cd* g, cd* dg) const {
    if (n == 0) {
      *g = D;
      *dg = 0.0;
      return;
    }
    if (n == 1) {
      const cd r = Inv(x - a1);
      *g = cb1 * r + D;
      *dg = -cb1 * r * r;
      return;
    }
    if (n == 2) {
      // (x I - A)^-1 = adj / det for the 2 x 2.
      const cd m00 = x - a[0], m01 = -a[1], m10 = -a[2], m11 = x - a[3];
      const cd inv = Inv(m00 * m11 - m01 * m10);
      const cd v0 = (m11 * b[0] - m01 * b[1]) * inv, v1 = (m00 * b[1] - m10 * b[0]) * inv;
      const cd w0 = (m11 * v0 - m01 * v1) * inv, w1 = (m00 * v1 - m10 * v0) * inv;
      *g = c[0] * v0 + c[1] * v1 + D;
      *dg = -(c[0] * w0 + c[1] * w1);
      return;
    }
    if (diagonal) {
      cd gv = D, dgv = 0.0;
      for (size_t i = 0; i < da.size(); ++i) {
        const cd r = Inv(x - da[i]);
        gv += dr[i] * r;
        dgv -= dr[i] * r * r;
      }
      *g = gv;
      *dg = dgv;
      return;
    }
    if (poly && EvalPoly(x, g, dg)) return;
    EvalGeneral(x, g, dg);
  }
  void EvalGeneral(cd x, cd* g, cd* dg) const {
    // Gaussian elimination with partial pivoting on [x I - A | B], then
    // v = (x I - A)^-1 B and w = (x I - A)^-1 v.
    cd M[kMaxBlock * kMaxBlock], v[kMaxBlock], w[kMaxBlock];
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) M[i + n * j] = (i == j ? x : cd(0.0)) - A(i, j);
    for (int i = 0; i < n; ++i) v[i] = B(i);
    int perm[kMaxBlock];
    for (int k = 0; k < n; ++k) {
      int piv = k;
      for (int i = k + 1; i < n; ++i)
        if (std::norm(M[i + n * k]) > std::norm(M[piv + n * k])) piv = i;
      perm[k] = piv;
      if (piv != k) {
        for (int j = 0; j < n; ++j) std::swap(M[k + n * j], M[piv + n * j]);
        std::swap(v[k], v[piv]);
      }
      const cd ip = Inv(M[k + n * k]);
      for (int i = k + 1; i < n; ++i) {
        const cd l = M[i + n * k] * ip;
        M[i + n * k] = l;
        for (int j = k + 1; j < n; ++j) M[i + n * j] -= l * M[k + n * j];
        v[i] -= l * v[k];
      }
    }
    for (int i = n - 1; i >= 0; --i) {
      for (int q = i + 1; q < n; ++q) v[i] -= M[i + n * q] * v[q];
      v[i] *= Inv(M[i + n * i]);
    }
    // w: the same factors on v: every row swap first (L's columns were
    // permuted by the later swaps, as LAPACK's getrf leaves them), then L,
    // then U.
    for (int i = 0; i < n; ++i) w[i] = v[i];
    for (int k = 0; k < n; ++k)
      if (perm[k] != k) std::swap(w[k], w[perm[k]]);
    for (int k = 0; k < n; ++k)
      for (int i = k + 1; i < n; ++i) w[i] -= M[i + n * k] * w[k];
    for (int i = n - 1; i >= 0; --i) {
      for (int q = i + 1; q < n; ++q) w[i] -= M[i + n * q] * w[q];
      w[i] *= Inv(M[i + n * i]);
    }
    cd gv = D, dgv = 0.0;
    for (int i = 0; i < n; ++i) {
      gv += C(i) * v[i];
      dgv -= C(i) * w[i];
    }
    *g = gv;
    *dg = dgv;
  }
};

// A chain of blocks in series: K = prod G_b, K' by the product rule.
struct Chain {
  std::vector<Block> blocks;
  void Eval(cd x, cd* k, cd* dk, size_t from = 0) const {
    cd p = 1.0, dp = 0.0;
    for (size_t i = from; i < blocks.size(); ++i) {
      const Block& b = blocks[i];
      cd g, dg;
      b.Eval(x, &g, &dg);
      dp = dp * g + p * dg;
      p *= g;
    }
    *k = p;
    *dk = dp;
  }
};

// The poles of a block (analytic up to 2 states, else dgeevx).
void BlockPoles(const StateSpace& g, std::vector<cd>* out) {
  const int n = g.states();
  if (n == 1) {
    out->push_back(g.A(0, 0));
  } else if (n == 2) {
    const double tr = g.A(0, 0) + g.A(1, 1);
    const double det = g.A(0, 0) * g.A(1, 1) - g.A(0, 1) * g.A(1, 0);
    const cd sq = std::sqrt(cd(0.25 * tr * tr - det, 0.0));
    // The larger root first, the other from the product (no cancellation).
    const cd r1 = 0.5 * tr + (tr >= 0 ? sq : -sq);
    out->push_back(r1);
    out->push_back(std::abs(r1) > 0 ? det / r1 : cd(0.0, 0.0));
  } else if (n > 2) {
    const GeneralEigenResult e = GeneralEigen(g.A, false, false);
    for (long i = 0; i < e.values.size(); ++i) out->push_back(e.values(i));
  }
}

// A chain's blocks as one system (first block first; c not empty).
StateSpace InSeries(const ControllerBlocks& c) {
  StateSpace g = c.front();
  for (size_t i = 1; i < c.size(); ++i) g = Series(g, c[i]);
  return g;
}

bool BlocksFit(const ControllerBlocks& c) {
  for (const StateSpace& b : c)
    if (b.states() > kMaxBlock) return false;
  return true;
}

bool SameBlocks(const ControllerBlocks& a, const ControllerBlocks& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const StateSpace &x = a[i], &y = b[i];
    if (x.A.rows() != y.A.rows() || x.B.rows() != y.B.rows() || x.C.cols() != y.C.cols())
      return false;
    if (x.A != y.A || x.B != y.B || x.C != y.C || x.D != y.D) return false;
  }
  return true;
}

// The continuous-time eigenvalue of a pole (z -> log(z) / T when sampled).
cd ContinuousPole(cd p, double T) {
  if (T <= 0) return p;
  const double r = std::abs(p);
  if (r < 1e-300) return cd(-std::numeric_limits<double>::infinity(), 0.0);
  return cd(std::log(r) / T, std::arg(p) / T);
}

bool SameSystem(const StateSpace& x, const StateSpace& y) {
  return x.A.rows() == y.A.rows() && x.B.cols() == y.B.cols() && x.C.rows() == y.C.rows() &&
         x.A == y.A && x.B == y.B && x.C == y.C && x.D == y.D;
}

// An actuator (3 inputs, 1 output) as its three SISO entries.
struct ActuatorRow {
  std::vector<Block> entries;
  explicit ActuatorRow(const StateSpace& a) {
    for (int c = 0; c < 3; ++c) entries.emplace_back(StateSpace{a.A, a.B.col(c), a.C, a.D.col(c)});
  }
  void Eval(cd x, cd* g, cd* dg) const {
    for (int c = 0; c < 3; ++c) entries[c].Eval(x, &g[c], &dg[c]);
  }
};

bool ActuatorFits(const StateSpace& a) {
  return a.inputs() == 3 && a.outputs() == 1 && a.states() <= kMaxBlock &&
         a.B.rows() == a.states() && a.C.cols() == a.states();
}

// The closed loop of a plant and its controllers (and, port form, actuators).
Eigen::MatrixXd CloseLoop(const LoopPlant& plant, const std::vector<ControllerBlocks>& k,
                          const std::vector<StateSpace>* actuators) {
  std::vector<StateSpace> series;
  for (const ControllerBlocks& c : k) {
    if (c.empty()) throw std::invalid_argument("a closed loop with an empty controller chain");
    series.push_back(InSeries(c));
  }
  if (!plant.ports) {
    Eigen::MatrixXd A, B;
    CloseAtControllers(plant, series, &A, &B);
    return A;
  }
  const int na = static_cast<int>(k.size()), np = static_cast<int>(plant.A.rows());
  if (!actuators || static_cast<int>(actuators->size()) != na || plant.B.cols() != na ||
      plant.C.rows() != 3 * na)
    throw std::invalid_argument("a port-form loop needs one controller and actuator per axis");
  // H_j, inputs [e, r, r'], output F: the controller's output drives the
  // actuator's first input.
  std::vector<StateSpace> h(na);
  int n = np;
  for (int j = 0; j < na; ++j) {
    const StateSpace& c = series[j];
    const StateSpace& a = (*actuators)[j];
    const int nc = c.states(), nt = a.states();
    StateSpace& g = h[j];
    g.A = Eigen::MatrixXd::Zero(nc + nt, nc + nt);
    g.B = Eigen::MatrixXd::Zero(nc + nt, 3);
    g.C = Eigen::MatrixXd::Zero(1, nc + nt);
    g.D = Eigen::MatrixXd::Zero(1, 3);
    g.A.topLeftCorner(nc, nc) = c.A;
    g.A.block(nc, 0, nt, nc) = a.B.col(0) * c.C;
    g.A.bottomRightCorner(nt, nt) = a.A;
    g.B.block(0, 0, nc, 1) = c.B;
    g.B.block(nc, 0, nt, 1) = a.B.col(0) * c.D(0, 0);
    g.B.block(nc, 1, nt, 2) = a.B.rightCols(2);
    g.C.leftCols(nc) = a.D(0, 0) * c.C;
    g.C.rightCols(nt) = a.C;
    g.D(0, 0) = a.D(0, 0) * c.D(0, 0);
    g.D.rightCols(2) = a.D.rightCols(2);
    n += nc + nt;
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  A.topLeftCorner(np, np) = plant.A;
  int x0 = np;
  for (int j = 0; j < na; ++j) {
    const StateSpace& g = h[j];
    const int m = g.states();
    Eigen::MatrixXd Y(3, np);  // [e_j; r_j; r_j'] = Y x
    for (int c = 0; c < 3; ++c) Y.row(c) = plant.C.row(c * na + j);
    A.topLeftCorner(np, np) += plant.B.col(j) * (g.D * Y);
    A.block(0, x0, np, m) = plant.B.col(j) * g.C;
    A.block(x0, 0, m, np) = g.B * Y;
    A.block(x0, x0, m, m) = g.A;
    x0 += m;
  }
  return A;
}

}  // namespace

struct StabilityCounter::Impl {
  StabilityCountOptions opt;
  LoopPlant plant;
  double T = 0.0;  // sample period; 0: continuous
  int na = 0;      // axes
  int p = 1;       // plant outputs per axis (3: the port form, [e; r; r'])
  bool ok = true;
  std::string message;
  int states = 0;
  Eigen::VectorXcd poles;     // kept base poles
  Eigen::MatrixXcd residues;  // kept x (na * na), column-major T entries
  std::vector<Chain> base;    // per axis
  std::vector<ControllerBlocks> base_blocks;
  std::vector<StateSpace> base_act;  // port form: per axis
  std::vector<ActuatorRow> base_rows;
  struct Entry {
    Eigen::VectorXcd T, dT, K, dK;
  };
  // One boundary: the stability boundary (damping 0) or, continuous loops
  // only, the rays of damping ratio +-close_call_damping.
  struct Contour {
    double damping = 0.0;
    cd dir{0.0, 1.0};        // s = w dir on the upper ray
    double threshold = 0.0;  // a root is outside when Re > threshold |root|
    int z0 = 0, zk0 = 0;
    bool ok = true;
    std::string message;
    // Base values at the memo points, filled on the contour's first count
    // (once, for every thread).
    mutable std::once_flag filled;
    mutable int memo_shift = 0;
    mutable std::vector<Eigen::VectorXcd> memo_T, memo_dT, memo_K, memo_dK;
    // And at the first points of every finer level (t = k 2^-L, k < 64): the
    // slow modes (an integrator's) sit within 1e-6 of the contour's start.
    mutable std::unordered_map<std::uint64_t, Entry> memo_start;
  };
  std::deque<Contour> contours;  // not moved once built (once_flag)

  void Fill(const Contour& c) const {
    const int level = opt.memo_level;
    c.memo_shift = kTop - level;
    const int count = (1 << level) + 1;
    c.memo_T.resize(count);
    c.memo_dT.resize(count);
    c.memo_K.resize(count);
    c.memo_dK.resize(count);
    for (int i = 0; i < count; ++i) {
      cd x, dx;
      if (!Point(c, static_cast<std::uint64_t>(i) << c.memo_shift, &x, &dx)) continue;
      BaseT(x, &c.memo_T[i], &c.memo_dT[i]);
      BaseK(x, &c.memo_K[i], &c.memo_dK[i]);
    }
    for (int l = level + 1; l <= 50; ++l)
      for (std::uint64_t k = 1; k < 64; k += 2) {
        const std::uint64_t idx = k << (kTop - l);
        cd x, dx;
        if (!Point(c, idx, &x, &dx)) continue;
        Entry& entry = c.memo_start[idx];
        BaseT(x, &entry.T, &entry.dT);
        BaseK(x, &entry.K, &entry.dK);
      }
  }

  // Contour point of parameter index idx: x and dx/dt.
  bool Point(const Contour& ct, std::uint64_t idx, cd* x, cd* dxdt) const {
    const double t = std::ldexp(static_cast<double>(idx), -kTop);
    if (T > 0) {
      if (ct.damping == 0.0) {
        *x = std::polar(1.0, kPi * t);
        *dxdt = cd(0.0, kPi) * *x;
        return true;
      }
      // z = e^{s T} along the ray s = w dir, w T from 0 to pi / Im(dir): from
      // z = 1 to the negative real axis (a closed spiral with its mirror).
      const cd a = (kPi / ct.dir.imag()) * ct.dir;
      *x = std::exp(t * a);
      *dxdt = a * *x;
      return true;
    }
    if (idx >= kOne) return false;  // s = infinity
    const double phi = 0.5 * kPi * t;
    const double c = std::cos(phi);
    if (ct.damping == 0.0) {
      *x = cd(0.0, opt.w_ref * std::tan(phi));
      *dxdt = cd(0.0, opt.w_ref * 0.5 * kPi / (c * c));
    } else {
      *x = opt.w_ref * std::tan(phi) * ct.dir;
      *dxdt = opt.w_ref * 0.5 * kPi / (c * c) * ct.dir;
    }
    return true;
  }
  // Outside the contour (counted): Re l > threshold |l| (s-plane).
  bool Outside(const Contour& ct, cd l) const { return l.real() > ct.threshold * std::abs(l); }
  bool OnContour(const Contour& ct, cd l) const {
    return std::abs(l.real() - (ct.damping == 0.0 ? 0.0 : ct.threshold) * std::abs(l)) <=
           opt.resolution * std::abs(l);
  }
  const Contour* Find(double damping) const {
    for (const Contour& c : contours)
      if (c.damping == damping) return &c;
    return nullptr;
  }
  double FrequencyHz(cd x) const {
    return T > 0 ? std::arg(x) / (2.0 * kPi * T) : x.imag() / (2.0 * kPi);
  }
  void BaseT(cd x, Eigen::VectorXcd* Tv, Eigen::VectorXcd* dTv) const {
    Eigen::VectorXcd c(poles.size());
    for (long k = 0; k < poles.size(); ++k) c(k) = Inv(x - poles(k));
    *Tv = residues.transpose() * c;
    *dTv = -(residues.transpose() * c.cwiseProduct(c));
  }
  // K0 of every axis (entries 0..na-1) and the series after its first block
  // (na..2na-1; a design that changes only that block, the P + I + D, shares it).
  // Port form: K0 (0..na-1) and the actuator's row (na + 3 j + c).
  void BaseK(cd x, Eigen::VectorXcd* K, Eigen::VectorXcd* dK) const {
    if (p == 3) {
      K->resize(4 * na);
      dK->resize(4 * na);
      for (int j = 0; j < na; ++j) {
        base[j].Eval(x, &(*K)(j), &(*dK)(j));
        base_rows[j].Eval(x, &(*K)(na + 3 * j), &(*dK)(na + 3 * j));
      }
      return;
    }
    K->resize(2 * na);
    dK->resize(2 * na);
    for (int j = 0; j < na; ++j) {
      cd s, ds, g, dg;
      base[j].Eval(x, &s, &ds, 1);
      base[j].blocks.front().Eval(x, &g, &dg);
      (*K)(j) = g * s;
      (*dK)(j) = dg * s + g * ds;
      (*K)(na + j) = s;
      (*dK)(na + j) = ds;
    }
  }
};

StabilityCounter::StabilityCounter(LoopPlant ports, std::vector<AxisDesign> base,
                                   StabilityCountOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->opt = options;
  std::vector<ControllerBlocks> k;
  std::vector<StateSpace> a;
  for (AxisDesign& d : base) {
    k.push_back(std::move(d.controller));
    a.push_back(std::move(d.actuator));
  }
  if (!ports.ports) {
    impl_->ok = false;
    impl_->message = "a design per axis needs a port-form plant";
    return;
  }
  Init(std::move(ports), std::move(k), std::move(a));
}

StabilityCounter::StabilityCounter(LoopPlant plant, std::vector<ControllerBlocks> base,
                                   StabilityCountOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->opt = options;
  if (plant.ports) {
    impl_->ok = false;
    impl_->message = "a port-form plant needs a design (controller and actuator) per axis";
    return;
  }
  Init(std::move(plant), std::move(base), {});
}

void StabilityCounter::Init(LoopPlant plant, std::vector<ControllerBlocks> base,
                            std::vector<StateSpace> actuators) {
  Impl& m = *impl_;
  m.T = plant.T;
  m.plant = plant;
  m.na = static_cast<int>(base.size());
  m.p = plant.ports ? 3 : 1;
  const auto fail = [&m](std::string why) {
    m.ok = false;
    m.message = std::move(why);
  };
  if (m.na == 0 || m.na > kMaxAxes || plant.B.cols() != m.na || plant.C.rows() != m.p * m.na) {
    fail(fmt::format("{} controller axes (1 to {} with one plant input and {} output(s) each)",
                     m.na, kMaxAxes, m.p));
    return;
  }
  if (m.p == 3) {
    if (m.T > 0) {
      fail("a port-form plant is continuous");
      return;
    }
    if (static_cast<int>(actuators.size()) != m.na) {
      fail(fmt::format("{} actuators for {} axes", actuators.size(), m.na));
      return;
    }
    for (const StateSpace& a : actuators) {
      if (!ActuatorFits(a)) {
        fail(fmt::format("an actuator that is not 3 inputs, 1 output and at most {} states",
                         kMaxBlock));
        return;
      }
      m.base_rows.emplace_back(a);
    }
    m.base_act = std::move(actuators);
  }
  if (m.T <= 0 && !(m.opt.w_ref > 0)) {
    fail("continuous loop without a reference frequency");
    return;
  }
  for (const ControllerBlocks& c : base) {
    if (c.empty() || !BlocksFit(c)) {
      fail(fmt::format("a controller chain that is empty or has a block of more than {} states",
                       kMaxBlock));
      return;
    }
    Chain ch;
    for (const StateSpace& b : c) ch.blocks.emplace_back(b);
    m.base.push_back(std::move(ch));
  }
  m.base_blocks = base;
  const Eigen::MatrixXd A0 = CloseLoop(plant, base, &m.base_act);
  const int n = static_cast<int>(A0.rows()), np = static_cast<int>(plant.A.rows());
  const int ne = m.p * m.na;  // T0 rows
  m.states = n;
  Eigen::MatrixXd Bc = Eigen::MatrixXd::Zero(n, m.na), Cc = Eigen::MatrixXd::Zero(ne, n);
  Bc.topRows(np) = plant.B;
  Cc.leftCols(np) = plant.C;
  const GeneralEigenResult e = GeneralEigen(A0, true, false);
  if (e.info != 0) {
    fail(fmt::format("dgeevx failed on the base loop (info {})", e.info));
    return;
  }
  const double tol = m.opt.unstable_tolerance;
  {
    m.contours.emplace_back().threshold = tol;
    const double zc = m.opt.close_call_damping;
    if (zc > 0 && zc < 1)
      for (double d : {zc, -zc}) {
        Impl::Contour& c = m.contours.emplace_back();
        c.damping = d;
        c.dir = cd(-d, std::sqrt(1.0 - d * d));
        c.threshold = -d;
      }
  }
  // Residues (C r_k)(R^-1 B)_k: R^-1 rather than the left eigenvectors, which
  // a repeated eigenvalue (x and y alike at standstill) leaves unpaired.
  const Eigen::MatrixXcd CR = Cc.cast<cd>() * e.vectors;
  const Eigen::MatrixXcd RB = e.vectors.partialPivLu().solve(Bc.cast<cd>());
  Eigen::MatrixXcd res(n, ne * m.na);
  Eigen::VectorXd rnorm(n);
  for (int k = 0; k < n; ++k) {
    const cd l = ContinuousPole(e.values(k), m.T);
    for (Impl::Contour& c : m.contours)
      if (m.Outside(c, l)) ++c.z0;
    Eigen::MatrixXcd Rk = CR.col(k) * RB.row(k);
    res.row(k) = Eigen::Map<Eigen::RowVectorXcd>(Rk.data(), ne * m.na);
    rnorm(k) = res.row(k).cwiseAbs().maxCoeff();
    if (!std::isfinite(rnorm(k))) {
      fail("a defective eigenvalue of the base loop (residue not finite)");
      return;
    }
  }
  const double rmax = rnorm.size() ? rnorm.maxCoeff() : 0.0;
  std::vector<int> kept;
  for (int k = 0; k < n; ++k)
    if (rnorm(k) > 1e-15 * rmax) kept.push_back(k);
  m.poles.resize(static_cast<long>(kept.size()));
  m.residues.resize(static_cast<long>(kept.size()), ne * m.na);
  for (size_t i = 0; i < kept.size(); ++i) {
    m.poles(static_cast<long>(i)) = e.values(kept[i]);
    m.residues.row(static_cast<long>(i)) = res.row(kept[i]);
    const cd l = ContinuousPole(e.values(kept[i]), m.T);
    if (m.OnContour(m.contours[0], l)) {
      fail(fmt::format("a mode of the base loop on the stability boundary ({:.6g} Hz)",
                       l.imag() / (2.0 * kPi)));
      return;
    }
    for (size_t c = 1; c < m.contours.size(); ++c)
      if (m.OnContour(m.contours[c], l) && m.contours[c].ok) {
        m.contours[c].ok = false;
        m.contours[c].message =
            fmt::format("a mode of the base loop on the damping {:g} boundary ({:.6g} Hz)",
                        m.contours[c].damping, l.imag() / (2.0 * kPi));
      }
  }
  for (int j = 0; j < m.na; ++j) {
    std::vector<cd> poles;
    for (const StateSpace& b : base[j]) BlockPoles(b, &poles);
    if (m.p == 3) BlockPoles(m.base_act[j], &poles);
    for (const cd p : poles) {
      const cd l = ContinuousPole(p, m.T);
      for (Impl::Contour& ct : m.contours)
        if (m.Outside(ct, l)) ++ct.zk0;
    }
  }
  // The pole-residue form against direct solves of the base loop.
  for (double t : {0.13, 0.37, 0.61, 0.89}) {
    cd x, dx;
    m.Point(m.contours[0], static_cast<std::uint64_t>(std::ldexp(t, kTop)), &x, &dx);
    Eigen::MatrixXcd Mx = -A0.cast<cd>();
    Mx.diagonal().array() += x;
    const Eigen::MatrixXcd direct =
        Cc.cast<cd>() * Eigen::PartialPivLU<Eigen::MatrixXcd>(Mx).solve(Bc.cast<cd>());
    Eigen::VectorXcd Tv, dTv;
    m.BaseT(x, &Tv, &dTv);
    const Eigen::MatrixXcd pr = Eigen::Map<const Eigen::MatrixXcd>(Tv.data(), ne, m.na);
    const double err = (pr - direct).norm() / std::max(direct.norm(), 1e-300);
    if (!(err <= 1e-5)) {
      fail(
          fmt::format("the base loop's eigenvectors reproduce its transfer only to {:.1e} at "
                      "{:.6g} Hz",
                      err, m.FrequencyHz(x)));
      return;
    }
  }
}

StabilityCounter::~StabilityCounter() = default;
bool StabilityCounter::ok() const { return impl_->ok; }
const std::string& StabilityCounter::message() const { return impl_->message; }
int StabilityCounter::base_unstable() const { return impl_->contours.front().z0; }
int StabilityCounter::base_states() const { return impl_->states; }
const LoopPlant& StabilityCounter::plant() const { return impl_->plant; }
bool StabilityCounter::ports() const { return impl_->p == 3; }

namespace {

int UnstableOf(const Eigen::VectorXcd& values, double T, double tolerance) {
  int n = 0;
  for (long i = 0; i < values.size(); ++i) {
    const cd l = ContinuousPole(values(i), T);
    if (l.real() > tolerance * std::abs(l)) ++n;
  }
  return n;
}

}  // namespace

namespace {

void SplitDesign(const std::vector<AxisDesign>& design, std::vector<ControllerBlocks>* k,
                 std::vector<StateSpace>* a) {
  for (const AxisDesign& d : design) {
    k->push_back(d.controller);
    a->push_back(d.actuator);
  }
}

int EigenCount(const LoopPlant& plant, const std::vector<ControllerBlocks>& k,
               const std::vector<StateSpace>* a, double tolerance) {
  const GeneralEigenResult e = GeneralEigen(CloseLoop(plant, k, a), false, false);
  if (e.info != 0) throw std::runtime_error(fmt::format("dgeevx failed (info {})", e.info));
  return UnstableOf(e.values, plant.T, tolerance);
}

// DecideCount (header) for a count at a damping ratio (null: no counter) and
// the closed loop's matrix.
DecidedCount Decide(const std::function<StabilityCount(double)>* counter, const LoopPlant& plant,
                    const std::function<Eigen::MatrixXd()>& closed,
                    const std::function<Descriptor()>& full, bool report_close_calls,
                    double tolerance) {
  DecidedCount out;
  const auto note = [&out](std::string why) {
    if (out.reason.empty()) out.reason = std::move(why);
  };
  const auto count = [&](double damping, StabilityCount* c) {
    *c = (*counter)(damping);
    ++out.counts;
    out.points += c->points;
    if (!c->certified) note(fmt::format("count below damping {:g}: {}", damping, c->reason));
    return c->certified;
  };
  const bool refine = plant.T <= 0 && static_cast<bool>(full);
  const double zc = kCloseCallDamping;
  if (counter && !refine) {
    // No full model: the count at the boundary decides. With close calls
    // wanted the count below zc comes first: none there is stable with no
    // close call in one count; otherwise the boundary's count decides and a
    // stable verdict reports the roots below zc.
    StabilityCount c0, cl;
    if (report_close_calls && count(zc, &cl)) {
      if (cl.unstable == 0) return out;
      if (count(0.0, &c0)) {
        out.unstable = c0.unstable;
        if (c0.unstable == 0) out.close_calls = cl.unstable;
        return out;
      }
    } else if (!report_close_calls && count(0.0, &c0)) {
      out.unstable = c0.unstable;
      return out;
    }
  }
  if (counter && refine) {
    StabilityCount cl, cr, c0;
    if (count(zc, &cl)) {
      if (cl.unstable == 0) return out;  // no root within zc of the boundary or beyond
      if (count(-zc, &cr) && cr.unstable >= 1) {
        if (cr.unstable == cl.unstable) {
          out.unstable = cr.unstable;  // none in the cone
          return out;
        }
        if (count(0.0, &c0)) {
          out.unstable = c0.unstable;
          return out;
        }
      }
    }
  }
  // The reduced loop's eigenvalues.
  out.reduced_eigen = true;
  const GeneralEigenResult e = GeneralEigen(closed(), false, false);
  if (e.info != 0) throw std::runtime_error(fmt::format("dgeevx failed (info {})", e.info));
  out.unstable = UnstableOf(e.values, plant.T, tolerance);
  int clear = 0, in_cone = 0;  // in_cone: roots, conjugates both
  std::vector<cd> cone;
  for (long i = 0; i < e.values.size(); ++i) {
    const cd l = ContinuousPole(e.values(i), plant.T);
    const double d = DampingRatioOf(l);
    if (d < -zc) ++clear;
    if (std::abs(d) <= zc) ++in_cone;
    if (std::abs(d) <= zc && l.imag() >= 0) cone.push_back(l);
  }
  if (clear > 0 || cone.empty()) return out;  // decided by the roots outside the cone
  if (!refine) {                              // no full model to refine on: reported
    out.close_calls = report_close_calls && out.unstable == 0 ? in_cone : 0;
    return out;
  }
  const Descriptor d = full();
  const std::vector<RefinedRoot> r = RefineOnFullModel(d, cone);
  int unstable = 0;
  bool decided = true;
  for (const RefinedRoot& x : r) {
    if (!x.ok || !x.decided) {
      decided = false;
      note(fmt::format("refinement of the root at {:.6g} Hz (damping {:.2e}): {}",
                       x.reduced.imag() / (2.0 * kPi), DampingRatioOf(x.reduced), x.message));
      break;
    }
    if (x.lambda.real() > tolerance * std::abs(x.lambda)) unstable += x.reduced.imag() > 0 ? 2 : 1;
  }
  if (decided) {
    out.refined = static_cast<int>(r.size());
    out.unstable = unstable;
    return out;
  }
  // The dense full model decides (the reference; rare).
  out.full_eigen = true;
  const GeneralEigenResult f = GeneralEigen(Eigen::MatrixXd(ToStateSpace(d).A), false, false);
  if (f.info != 0) throw std::runtime_error(fmt::format("dgeevx failed (info {})", f.info));
  out.unstable = UnstableOf(f.values, 0.0, tolerance);
  return out;
}

}  // namespace

int EigenvalueCount(const LoopPlant& plant, const std::vector<ControllerBlocks>& k,
                    double tolerance) {
  if (plant.ports)
    throw std::invalid_argument("EigenvalueCount: a port-form plant needs a design per axis");
  return EigenCount(plant, k, nullptr, tolerance);
}

int EigenvalueCount(const LoopPlant& ports, const std::vector<AxisDesign>& design,
                    double tolerance) {
  std::vector<ControllerBlocks> k;
  std::vector<StateSpace> a;
  SplitDesign(design, &k, &a);
  return EigenCount(ports, k, &a, tolerance);
}

Eigen::MatrixXd CloseAtPorts(const LoopPlant& ports, const std::vector<AxisDesign>& design) {
  std::vector<ControllerBlocks> k;
  std::vector<StateSpace> a;
  SplitDesign(design, &k, &a);
  return CloseLoop(ports, k, &a);
}

DecidedCount DecideCount(const StabilityCounter* counter, const LoopPlant& plant,
                         const std::vector<ControllerBlocks>& k,
                         const std::function<Descriptor()>& full, bool report_close_calls,
                         double tolerance) {
  const std::function<StabilityCount(double)> count = [&](double d) {
    return counter->Count(k, d);
  };
  return Decide(
      counter ? &count : nullptr, plant, [&] { return CloseLoop(plant, k, nullptr); }, full,
      report_close_calls, tolerance);
}

DecidedCount DecideCount(const StabilityCounter* counter, const LoopPlant& ports,
                         const std::vector<AxisDesign>& design,
                         const std::function<Descriptor()>& full, bool report_close_calls,
                         double tolerance) {
  std::vector<ControllerBlocks> k;
  std::vector<StateSpace> a;
  SplitDesign(design, &k, &a);
  const std::function<StabilityCount(double)> count = [&](double d) {
    return counter->Count(design, d);
  };
  return Decide(
      counter ? &count : nullptr, ports, [&] { return CloseLoop(ports, k, &a); }, full,
      report_close_calls, tolerance);
}

StabilityCount StabilityCounter::Count(const std::vector<ControllerBlocks>& k,
                                       double damping) const {
  if (impl_->ok && impl_->p == 3) {
    StabilityCount out;
    out.reason = "a port-form counter counts a design (controller and actuator) per axis";
    return out;
  }
  return CountDesign(k, nullptr, damping);
}

StabilityCount StabilityCounter::Count(const std::vector<AxisDesign>& design,
                                       double damping) const {
  if (impl_->ok && impl_->p != 3) {
    StabilityCount out;
    out.reason = "a design per axis needs a port-form counter";
    return out;
  }
  std::vector<ControllerBlocks> k;
  std::vector<StateSpace> a;
  SplitDesign(design, &k, &a);
  return CountDesign(k, &a, damping);
}

StabilityCount StabilityCounter::CountDesign(const std::vector<ControllerBlocks>& k,
                                             const std::vector<StateSpace>* acts,
                                             double damping) const {
  const Impl& m = *impl_;
  StabilityCount out;
  if (!m.ok) {
    out.reason = m.message;
    return out;
  }
  const Impl::Contour* ctp = m.Find(damping);
  if (!ctp) {
    out.reason = fmt::format("no contour at damping ratio {:g} ({} loop)", damping,
                             m.T > 0 ? "a sampled-data" : "this");
    return out;
  }
  const Impl::Contour& ct = *ctp;
  if (!ct.ok) {
    out.reason = ct.message;
    return out;
  }
  std::call_once(ct.filled, [&] { m.Fill(ct); });
  if (static_cast<int>(k.size()) != m.na) {
    out.reason = fmt::format("{} controllers for {} axes", k.size(), m.na);
    return out;
  }
  const int na = m.na;
  for (const ControllerBlocks& c : k)
    if (c.empty() || !BlocksFit(c)) {
      out.reason = fmt::format(
          "a controller chain that is empty or has a block of more than {} states", kMaxBlock);
      return out;
    }
  const bool ports = m.p == 3;
  if (ports != (acts != nullptr) || (ports && static_cast<int>(acts->size()) != na)) {
    out.reason = fmt::format("{} actuators for {} axes of a {} counter", acts ? acts->size() : 0,
                             na, ports ? "port-form" : "plain");
    return out;
  }
  if (ports)
    for (const StateSpace& a : *acts)
      if (!ActuatorFits(a)) {
        out.reason = fmt::format("an actuator that is not 3 inputs, 1 output and at most {} states",
                                 kMaxBlock);
        return out;
      }
  // Distinct designs (axes with the same controller, and actuator, share the
  // evaluations).
  std::vector<Chain> chains;
  std::vector<ActuatorRow> rows;  // port form: per distinct design
  std::vector<int> which(na);
  std::vector<int> first;
  std::vector<int> zk_of;  // unstable poles per distinct design
  int zk = 0;
  for (int j = 0; j < na; ++j) {
    which[j] = -1;
    for (size_t c = 0; c < first.size(); ++c)
      if (SameBlocks(k[j], k[first[c]]) && (!ports || SameSystem((*acts)[j], (*acts)[first[c]])))
        which[j] = static_cast<int>(c);
    if (which[j] < 0) {
      which[j] = static_cast<int>(chains.size());
      first.push_back(j);
      Chain ch;
      for (const StateSpace& b : k[j]) ch.blocks.emplace_back(b);
      chains.push_back(std::move(ch));
      if (ports) rows.emplace_back((*acts)[j]);
    }
    if (first[which[j]] != j) {  // the same design as an earlier axis
      zk += zk_of[which[j]];
      continue;
    }
    std::vector<cd> poles;
    for (const StateSpace& b : k[j]) BlockPoles(b, &poles);
    if (ports) BlockPoles((*acts)[j], &poles);
    zk_of.push_back(0);
    for (const cd p : poles) {
      const cd l = ContinuousPole(p, m.T);
      if (m.Outside(ct, l)) ++zk_of.back();
      if (m.OnContour(ct, l)) {
        out.reason =
            fmt::format("a controller pole on the boundary ({:.6g} Hz)", l.imag() / (2.0 * kPi));
        out.at_hz = l.imag() / (2.0 * kPi);
        return out;
      }
    }
    zk += zk_of.back();
  }

  // A chain whose blocks after the first are the base's on every axis it
  // serves needs only that first block per point (the series is kept).
  // Port form: a design whose controller (actuator) is the base's on every
  // axis it serves takes its value from the base values.
  std::vector<char> tail_shared(chains.size(), 1), ctrl_base(chains.size(), 1),
      act_base(chains.size(), 1);
  for (int j = 0; j < na; ++j) {
    const ControllerBlocks& a = k[j];
    const ControllerBlocks& b = m.base_blocks[j];
    if (ports) {
      tail_shared[which[j]] = 0;
      ctrl_base[which[j]] &= static_cast<char>(SameBlocks(a, b));
      act_base[which[j]] &= static_cast<char>(SameSystem((*acts)[j], m.base_act[j]));
      continue;
    }
    tail_shared[which[j]] &= static_cast<char>(
        a.size() == b.size() && SameBlocks(ControllerBlocks(a.begin() + 1, a.end()),
                                           ControllerBlocks(b.begin() + 1, b.end())));
  }
  std::vector<cd> av(3 * rows.size()), dav(3 * rows.size());
  struct Val {
    cd f = 1.0, g = 0.0;  // f and d log f / dt
    double hz = 0.0;
  };
  int points = 0, fresh = 0;
  double min_abs = std::numeric_limits<double>::infinity();
  std::vector<cd> kv(chains.size()), dkv(chains.size());
  const auto eval = [&](std::uint64_t idx, Val* v) -> bool {
    ++points;
    cd x, dxdt;
    if (!m.Point(ct, idx, &x, &dxdt)) {  // s = infinity: T0 = 0
      *v = Val{1.0, 0.0, std::numeric_limits<double>::infinity()};
      return true;
    }
    v->hz = m.FrequencyHz(x);
    Eigen::VectorXcd Tl, dTl, K0l, dK0l;
    const Eigen::VectorXcd *Tv, *dTv, *K0, *dK0;
    const std::uint64_t mask = (std::uint64_t{1} << ct.memo_shift) - 1;
    if ((idx & mask) == 0) {
      const size_t i = static_cast<size_t>(idx >> ct.memo_shift);
      Tv = &ct.memo_T[i];
      dTv = &ct.memo_dT[i];
      K0 = &ct.memo_K[i];
      dK0 = &ct.memo_dK[i];
    } else if (const auto it = ct.memo_start.find(idx); it != ct.memo_start.end()) {
      Tv = &it->second.T;
      dTv = &it->second.dT;
      K0 = &it->second.K;
      dK0 = &it->second.dK;
    } else {
      ++fresh;
      m.BaseT(x, &Tl, &dTl);
      m.BaseK(x, &K0l, &dK0l);
      Tv = &Tl;
      dTv = &dTl;
      K0 = &K0l;
      dK0 = &dK0l;
    }
    cd M[kMaxAxes * kMaxAxes], Mp[kMaxAxes * kMaxAxes];
    if (ports) {
      for (size_t c = 0; c < chains.size(); ++c) {
        if (!ctrl_base[c]) chains[c].Eval(x, &kv[c], &dkv[c]);
        if (!act_base[c]) rows[c].Eval(x, &av[3 * c], &dav[3 * c]);
      }
      // M = I - (H - H0) T0, T0 (3 na x na) entry (c na + j, l) at
      // c na + j + 3 na l; H_j = [a_u k, a_r, a_v].
      const int ne = 3 * na;
      for (int j = 0; j < na; ++j) {
        const int c = which[j];
        const cd k0 = (*K0)(j), dk0 = (*dK0)(j);
        const cd* a0 = &(*K0)(na + 3 * j);
        const cd* da0 = &(*dK0)(na + 3 * j);
        const cd kj = ctrl_base[c] ? k0 : kv[c], dkj = ctrl_base[c] ? dk0 : dkv[c];
        const cd* a = act_base[c] ? a0 : &av[3 * c];
        const cd* da = act_base[c] ? da0 : &dav[3 * c];
        const cd h[3] = {a[0] * kj - a0[0] * k0, a[1] - a0[1], a[2] - a0[2]};
        const cd dh[3] = {da[0] * kj + a[0] * dkj - da0[0] * k0 - a0[0] * dk0, da[1] - da0[1],
                          da[2] - da0[2]};
        for (int l = 0; l < na; ++l) {
          cd mv = j == l ? 1.0 : 0.0, mp = 0.0;
          for (int q = 0; q < 3; ++q) {
            const long i = q * na + j + static_cast<long>(ne) * l;
            mv -= h[q] * (*Tv)(i);
            mp -= dh[q] * (*Tv)(i) + h[q] * (*dTv)(i);
          }
          M[j + na * l] = mv;
          Mp[j + na * l] = mp;
        }
      }
      cd tr;
      DetAndTrace(na, M, Mp, &v->f, &tr);
      min_abs = std::min(min_abs, std::abs(v->f));
      v->g = tr * dxdt;
      return std::isfinite(v->f.real()) && std::isfinite(v->f.imag()) &&
             std::isfinite(v->g.real()) && std::isfinite(v->g.imag());
    }
    for (size_t c = 0; c < chains.size(); ++c)
      if (tail_shared[c])
        chains[c].blocks.front().Eval(x, &kv[c], &dkv[c]);  // the first block alone
      else
        chains[c].Eval(x, &kv[c], &dkv[c]);
    for (int j = 0; j < na; ++j) {
      cd kj = kv[which[j]], dkj = dkv[which[j]];
      if (tail_shared[which[j]]) {
        const cd sj = (*K0)(na + j), dsj = (*dK0)(na + j);
        dkj = dkj * sj + kj * dsj;
        kj *= sj;
      }
      const cd dk = kj - (*K0)(j);
      const cd ddk = dkj - (*dK0)(j);
      for (int i = 0; i < na; ++i) {
        const cd t = (*Tv)(i + na * j), dt = (*dTv)(i + na * j);
        M[i + na * j] = (i == j ? 1.0 : 0.0) - t * dk;
        Mp[i + na * j] = -(dt * dk + t * ddk);
      }
    }
    cd tr;
    DetAndTrace(na, M, Mp, &v->f, &tr);
    min_abs = std::min(min_abs, std::abs(v->f));
    v->g = tr * dxdt;
    return std::isfinite(v->f.real()) && std::isfinite(v->f.imag()) && std::isfinite(v->g.real()) &&
           std::isfinite(v->g.imag());
  };

  double delta = 0.0;
  std::string why;
  double why_hz = 0.0;
  // Accepts [a, b] or halves it; false when the evidence fails.
  const std::function<bool(std::uint64_t, const Val&, std::uint64_t, const Val&)> interval =
      [&](std::uint64_t a, const Val& va, std::uint64_t b, const Val& vb) -> bool {
    const double h = std::ldexp(static_cast<double>(b - a), -kTop);
    const cd q = vb.f * std::conj(va.f);  // arg and modulus of f_b / f_a
    const cd dl(0.5 * std::log(std::norm(vb.f) / std::norm(va.f)), std::atan2(q.imag(), q.real()));
    const cd pred = 0.5 * h * (va.g + vb.g);
    if (h * std::max(std::abs(va.g), std::abs(vb.g)) <= m.opt.max_step &&
        std::abs(dl - pred) <= m.opt.consistency) {
      delta += dl.imag();
      return true;
    }
    const double tm = std::ldexp(static_cast<double>(a + (b - a) / 2), -kTop);
    // The interval's width relative to its distance from the contour's start
    // (w = 0, z = 1): below the resolution a root is too close to tell.
    double rel = h / std::max(tm, 1e-300);
    if (m.T <= 0) {
      const double phi = 0.5 * kPi * tm;
      rel = h * 0.5 * kPi / (std::sin(phi) * std::cos(phi));
    }
    if ((b - a) < 2 || rel < m.opt.resolution || points >= m.opt.max_points) {
      why = points >= m.opt.max_points
                ? fmt::format("more than {} contour points", m.opt.max_points)
                : "a root or pole of the loop within the resolution of the stability boundary";
      why_hz = std::isfinite(va.hz) ? va.hz : vb.hz;
      return false;
    }
    const std::uint64_t c = a + (b - a) / 2;
    Val vc;
    if (!eval(c, &vc) || std::abs(vc.f) < m.opt.min_abs) {
      why = "the return difference vanishes on the stability boundary";
      why_hz = vc.hz;
      return false;
    }
    return interval(a, va, c, vc) && interval(c, vc, b, vb);
  };
  const std::uint64_t step = kOne >> m.opt.initial_level;
  Val va;
  bool good = eval(0, &va) && std::abs(va.f) >= m.opt.min_abs;
  if (!good) {
    why = "the return difference vanishes at zero frequency";
  }
  for (std::uint64_t a = 0; good && a < kOne; a += step) {
    Val vb;
    if (!eval(a + step, &vb) || std::abs(vb.f) < m.opt.min_abs) {
      why = "the return difference vanishes on the stability boundary";
      why_hz = vb.hz;
      good = false;
      break;
    }
    good = interval(a, va, a + step, vb);
    va = vb;
  }
  out.points = points;
  out.fresh_points = fresh;
  out.min_abs = min_abs;
  out.winding = delta / kPi;  // so far, when the evidence failed
  if (!good) {
    out.reason = why;
    out.at_hz = why_hz;
    return out;
  }
  const double w = out.winding;
  const long r = std::lround(w);
  if (std::abs(w - static_cast<double>(r)) > 0.05) {
    out.reason = fmt::format("the winding {:.3f} is not an integer", w);
    return out;
  }
  const long z = ct.z0 + zk - ct.zk0 - r;
  if (z < 0) {
    out.reason =
        fmt::format("a negative count ({}: base {}, controllers {} against {}, winding {})", z,
                    ct.z0, zk, ct.zk0, r);
    return out;
  }
  out.certified = true;
  out.unstable = static_cast<int>(z);
  return out;
}

namespace {

// Field-by-field equality of two controller specs (axes that share one are
// realised once). A field added to the specs must be compared here: the sizes
// below (x86-64, the supported platform) fail the build until it is.
static_assert(sizeof(void*) != 8 || (sizeof(ControllerSpec) == 176 && sizeof(LeadSpec) == 48 &&
                                     sizeof(NotchSpec) == 80 && sizeof(DigitalSpec) == 40),
              "SameSpec: a controller spec changed; compare its new fields");
bool SameSpec(const ControllerSpec& a, const ControllerSpec& b) {
  const auto same_lead = [](const LeadSpec& x, const LeadSpec& y) {
    return x.z0 == y.z0 && x.p0 == y.p0 && x.kld == y.kld && x.centre == y.centre &&
           x.gain == y.gain && x.gain_as == y.gain_as;
  };
  const auto same_notch = [](const NotchSpec& x, const NotchSpec& y) {
    return x.name == y.name && x.tracking == y.tracking && x.centre == y.centre &&
           x.harmonic == y.harmonic && x.q == y.q && x.on_from == y.on_from && x.on_to == y.on_to;
  };
  if (a.kp != b.kp || a.tau_p != b.tau_p || a.kd != b.kd || a.tau_d != b.tau_d ||
      a.kint != b.kint || a.tau_int != b.tau_int || a.lowpass != b.lowpass ||
      a.lowpass_order != b.lowpass_order || a.delay != b.delay || a.delay_order != b.delay_order ||
      a.min_tracking_frequency != b.min_tracking_frequency || a.leads.size() != b.leads.size() ||
      a.notches.size() != b.notches.size())
    return false;
  const DigitalSpec &x = a.digital, &y = b.digital;
  if (x.sample_rate_hz != y.sample_rate_hz || x.computation_delay != y.computation_delay ||
      x.prewarp != y.prewarp || x.anti_alias_hz != y.anti_alias_hz ||
      x.anti_alias_order != y.anti_alias_order)
    return false;
  for (size_t i = 0; i < a.leads.size(); ++i)
    if (!same_lead(a.leads[i], b.leads[i])) return false;
  for (size_t i = 0; i < a.notches.size(); ++i)
    if (!same_notch(a.notches[i], b.notches[i])) return false;
  return true;
}

}  // namespace

std::vector<ControllerBlocks> AnalysedControllerBlocks(const ClosedLoopModalSolver& solver,
                                                       const std::vector<ControllerSpec>& specs,
                                                       double omega) {
  std::vector<ControllerBlocks> out;
  for (size_t j = 0; j < specs.size(); ++j) {
    const ControllerSpec& c = specs[j];
    bool reused = false;
    for (size_t i = 0; i < j && !reused; ++i)
      if (SameSpec(specs[i], c)) {
        out.push_back(out[i]);
        reused = true;
      }
    if (reused) continue;
    ControllerBlocks blocks;
    const std::vector<ControllerBlock> chain =
        solver.sampled() ? DiscreteChain(c, omega)
                         : ControllerChain(DelayModelController(c), omega);
    for (const ControllerBlock& b : chain) blocks.push_back(b.system);
    out.push_back(std::move(blocks));
  }
  return out;
}

std::vector<AxisDesign> AnalysedAxisDesigns(const ClosedLoopModalSolver& solver,
                                            const std::vector<BearingSpec>& bearings,
                                            const std::vector<ControllerSpec>& specs,
                                            double omega) {
  if (solver.sampled())
    throw std::invalid_argument("AnalysedAxisDesigns: the port form is continuous");
  if (specs.size() != 2 * bearings.size())
    throw std::invalid_argument("AnalysedAxisDesigns: one controller per bearing axis");
  return AxisDesigns(AnalysedControllerBlocks(solver, specs, omega), bearings);
}

std::vector<AxisDesign> AxisDesigns(const std::vector<ControllerBlocks>& k,
                                    const std::vector<BearingSpec>& bearings) {
  if (k.size() != 2 * bearings.size())
    throw std::invalid_argument("AxisDesigns: one controller chain per bearing axis");
  std::vector<AxisDesign> out;
  for (size_t j = 0; j < k.size(); ++j) {
    const bool same = j % 2 == 1;  // both axes of a bearing share its actuator
    out.push_back({k[j], same ? out.back().actuator : ActuatorModel(bearings[j / 2])});
  }
  return out;
}

}  // namespace ambsynth
