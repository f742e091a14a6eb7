#include "ambsynth/analysis/campbell.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

#include "ambsynth/core/units.h"
#include "ambsynth/linalg/dense_eigen.h"

namespace ambsynth {

namespace {

bool WhirlCompatible(Whirl a, Whirl b) {
  return a == b || a == Whirl::kMixed || b == Whirl::kMixed;
}

// Pairs modes of `prev` with modes of `cur`; returns for each cur mode the
// index into prev or -1.
// Pairs are ranked by MAC, with a small preference for the nearer frequency
// so that modes of near-equal shape (a forward and a backward member) pair by
// continuity of frequency.
std::vector<int> Pair(const std::vector<Mode>& prev, const std::vector<Mode>& cur, double threshold,
                      double mac_length) {
  std::vector<std::tuple<double, int, int>> cand;
  for (size_t i = 0; i < prev.size(); ++i)
    for (size_t j = 0; j < cur.size(); ++j) {
      if (prev[i].label != "structure" || cur[j].label != "structure") {
        if (prev[i].label != cur[j].label) continue;
        const double w1 = std::abs(prev[i].lambda), w2 = std::abs(cur[j].lambda);
        const double jump = std::abs(w1 - w2) / std::max({w1, w2, 1e-300});
        if (jump < 0.1) cand.emplace_back(1.0 - jump, static_cast<int>(i), static_cast<int>(j));
        continue;
      }
      if (!WhirlCompatible(prev[i].whirl, cur[j].whirl)) continue;
      const double mac = Mac(prev[i].shape, cur[j].shape, mac_length);
      if (mac < threshold) continue;
      const double w1 = std::abs(prev[i].lambda), w2 = std::abs(cur[j].lambda);
      const double jump = std::abs(w1 - w2) / std::max({w1, w2, 1e-300});
      cand.emplace_back(mac - 0.1 * std::min(1.0, jump), static_cast<int>(i), static_cast<int>(j));
    }
  std::sort(cand.begin(), cand.end(), [](const auto& a, const auto& b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) > std::get<0>(b);
    return std::make_pair(std::get<1>(a), std::get<2>(a)) <
           std::make_pair(std::get<1>(b), std::get<2>(b));
  });
  std::vector<int> match(cur.size(), -1);
  std::vector<bool> used(prev.size(), false);
  for (const auto& [mac, i, j] : cand) {
    if (used[i] || match[j] >= 0) continue;
    used[i] = true;
    match[j] = i;
  }
  return match;
}

}  // namespace

CampbellResult Campbell(const ModalSolver& solver, const CampbellOptions& options) {
  std::vector<ModalResult> points;
  for (double w : options.speeds) points.push_back(solver.Solve(w));
  return TrackModes(std::move(points), options.mac_threshold, solver.mac_length());
}

CampbellResult TrackModes(std::vector<ModalResult> points, double mac_threshold,
                          double mac_length) {
  CampbellResult r;
  for (size_t s = 0; s < points.size(); ++s) {
    r.points.push_back(std::move(points[s]));
    const auto& modes = r.points.back().modes;
    std::vector<int> ids(modes.size(), -1);
    if (s == 0) {
      for (size_t k = 0; k < modes.size(); ++k) ids[k] = r.mode_count++;
    } else {
      std::vector<int> match = Pair(r.points[s - 1].modes, modes, mac_threshold, mac_length);
      for (size_t k = 0; k < modes.size(); ++k)
        ids[k] = match[k] >= 0 ? r.ids[s - 1][match[k]] : r.mode_count++;
    }
    r.ids.push_back(std::move(ids));
  }
  return r;
}

namespace {

// The mode of `res` most like `ref` (by MAC with compatible whirl); -1 if none.
int Follow(const ModalResult& res, const Mode& ref, double mac_length) {
  int best = -1;
  double best_mac = 0.3;
  for (size_t k = 0; k < res.modes.size(); ++k) {
    if (!WhirlCompatible(ref.whirl, res.modes[k].whirl)) continue;
    const double mac = Mac(ref.shape, res.modes[k].shape, mac_length);
    if (mac > best_mac) {
      best_mac = mac;
      best = static_cast<int>(k);
    }
  }
  return best;
}

}  // namespace

std::vector<CriticalSpeed> CriticalSpeeds(const ModalSolver& solver, const CampbellResult& c,
                                          const std::vector<int>& harmonics) {
  std::vector<CriticalSpeed> out;
  for (int h : harmonics) {
    for (size_t s = 0; s + 1 < c.points.size(); ++s) {
      const auto& p0 = c.points[s];
      const auto& p1 = c.points[s + 1];
      for (size_t k1 = 0; k1 < p1.modes.size(); ++k1) {
        const int id = c.ids[s + 1][k1];
        auto it = std::find(c.ids[s].begin(), c.ids[s].end(), id);
        if (it == c.ids[s].end()) continue;
        const Mode& m0 = p0.modes[it - c.ids[s].begin()];
        const Mode& m1 = p1.modes[k1];
        double a = p0.speed, b = p1.speed;
        double ga = m0.lambda.imag() - h * a, gb = m1.lambda.imag() - h * b;
        if (ga == 0.0 && s > 0) continue;  // counted in the previous interval
        if (ga * gb > 0.0 || (ga == 0.0 && gb == 0.0)) continue;
        // Safeguarded secant (Illinois) with the mode followed by MAC.
        Mode ref = m0;
        double x = a, gx = ga;
        bool converged = (ga == 0.0);
        Mode found = m0;
        if (gb == 0.0) {
          x = b;
          found = m1;
          converged = true;
        }
        int side = 0;
        for (int it2 = 0; it2 < 60 && !converged; ++it2) {
          x = (a * gb - b * ga) / (gb - ga);
          if (!(x > std::min(a, b) && x < std::max(a, b))) x = 0.5 * (a + b);
          ModalResult r = solver.Solve(x);
          int k = Follow(r, ref, solver.mac_length());
          if (k < 0) break;
          found = r.modes[k];
          ref = found;
          gx = found.lambda.imag() - h * x;
          if (std::abs(gx) <= 1e-9 * h * std::max(x, 1.0)) {
            converged = true;
            break;
          }
          // A bracket that shrinks without the mode meeting h Omega is a jump
          // of the tracked mode, not a crossing: not converged.
          if (std::abs(b - a) <= 1e-9 * x) break;
          if (gx * ga > 0) {
            a = x;
            ga = gx;
            if (side == -1) gb *= 0.5;
            side = -1;
          } else {
            b = x;
            gb = gx;
            if (side == 1) ga *= 0.5;
            side = 1;
          }
        }
        CriticalSpeed cs;
        cs.harmonic = h;
        cs.mode = id + 1;
        cs.speed = x;
        cs.freq_hz = h * x / (2.0 * kPi);
        cs.whirl = found.whirl;
        cs.converged = converged;
        out.push_back(cs);
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const CriticalSpeed& a, const CriticalSpeed& b) {
    return std::make_tuple(a.harmonic, a.speed, a.mode) <
           std::make_tuple(b.harmonic, b.speed, b.mode);
  });
  return out;
}

UcsResult UcsMap(const RotorModel& model, const UcsOptions& options) {
  std::vector<SpringSpec> varied, fixed;
  for (const auto& name : options.springs) {
    auto it = std::find_if(model.spec().springs.begin(), model.spec().springs.end(),
                           [&](const SpringSpec& s) { return s.name == name; });
    if (it == model.spec().springs.end())
      throw std::invalid_argument(fmt::format("no spring named '{}'", name));
  }
  for (const auto& s : model.spec().springs) {
    bool v =
        std::find(options.springs.begin(), options.springs.end(), s.name) != options.springs.end();
    (v ? varied : fixed).push_back(s);
  }
  const SparseMatrixD K0 = model.KElements() + model.SpringStiffness(fixed);
  const SparseMatrixD Czero(model.dof(), model.dof());
  UcsResult out;
  for (double k : options.stiffness) {
    std::vector<SpringSpec> vk = varied;
    for (auto& s : vk) {
      s.k = Eigen::Matrix2d::Identity() * k;
      s.c.setZero();
    }
    const SparseMatrixD K = K0 + model.SpringStiffness(vk);
    ModalOptions mo;
    mo.modes = options.modes > 0 ? options.modes : 200;
    mo.refine = false;
    ModalSolver solver(model, mo, K, Czero, SparseMatrixD());
    if (!solver.ok()) {
      out.skipped.emplace_back(k, solver.message());
      continue;
    }
    const int n = solver.retained_modes();
    const Eigen::VectorXd& w2 = solver.basis_omega2();
    Eigen::VectorXd is(n);
    bool positive = true;
    for (int j = 0; j < n; ++j) {
      if (w2(j) <= 0) positive = false;
      is(j) = 1.0 / std::sqrt(std::max(w2(j), 1e-300));
    }
    if (!positive) {
      out.skipped.emplace_back(k,
                               fmt::format("stiffness not positive definite (lowest omega^2 = "
                                           "{:.4g} (rad/s)^2): statically unstable or unsupported",
                                           w2(0)));
      continue;
    }
    Eigen::MatrixXcd H =
        Eigen::MatrixXcd::Identity(n, n) -
        std::complex<double>(0, 1) * solver.reduced_G().cast<std::complex<double>>();
    H = is.cast<std::complex<double>>().asDiagonal() * H *
        is.cast<std::complex<double>>().asDiagonal();
    HermitianEigenResult he = HermitianEigen(H);
    if (he.info != 0) {
      out.skipped.emplace_back(k, fmt::format("LAPACK zheevd info {}", he.info));
      continue;
    }
    int order = 0;
    for (long j = he.values.size() - 1; j >= 0 && order < options.critical_speeds; --j) {
      const double mu = he.values(j);
      if (mu <= 0) break;
      UcsPoint p;
      p.stiffness = k;
      p.order = ++order;
      p.speed = 1.0 / std::sqrt(mu);
      Eigen::VectorXcd y = is.cast<std::complex<double>>().cwiseProduct(he.vectors.col(j));
      Eigen::VectorXcd v =
          model.Expand(solver.basis().leftCols(n).cast<std::complex<double>>() * y);
      p.whirl = ClassifyWhirl(v, model.nodes());
      out.points.push_back(p);
    }
  }
  return out;
}

}  // namespace ambsynth
