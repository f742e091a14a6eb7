#include "ambsynth/rotor/rotor_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ambsynth {

int BodySpec::NodeCount() const {
  if (imported) return imported->nodes;
  int n = 1;
  for (const auto& s : sections) n += s.elements;
  return n;
}

int RotorModelSpec::NodeCount() const {
  int n = 0;
  for (const auto& b : bodies) n += b.NodeCount();
  return n;
}

namespace {
using Triplets = std::vector<Eigen::Triplet<double>>;

void AddSpring(const SpringSpec& s, bool damping, Triplets* t) {
  const Eigen::Matrix2d& m = damping ? s.c : s.k;
  const double tilt = damping ? s.c_tilt : s.k_tilt;
  auto add = [&](int ni, int nj, double sign) {
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        if (m(r, c) != 0.0)
          t->emplace_back(kDofPerNode * ni + r, kDofPerNode * nj + c, sign * m(r, c));
    if (tilt != 0.0) {
      t->emplace_back(kDofPerNode * ni + kDofA, kDofPerNode * nj + kDofA, sign * tilt);
      t->emplace_back(kDofPerNode * ni + kDofB, kDofPerNode * nj + kDofB, sign * tilt);
    }
  };
  add(s.node_i, s.node_i, 1.0);
  if (s.node_j >= 0) {
    add(s.node_j, s.node_j, 1.0);
    add(s.node_i, s.node_j, -1.0);
    add(s.node_j, s.node_i, -1.0);
  }
}

// Kc = -C_body J (header): J moves column x of C_body to y, y to x, a to b
// and b to a, with J's signs.
void AddCirculatory(const Triplets& c_body, Triplets* tkc) {
  for (const auto& t : c_body) {
    const int d = t.col() % kDofPerNode, base = t.col() - d;
    switch (d) {
      case kDofX:
        tkc->emplace_back(t.row(), base + kDofY, t.value());
        break;
      case kDofY:
        tkc->emplace_back(t.row(), base + kDofX, -t.value());
        break;
      case kDofA:
        tkc->emplace_back(t.row(), base + kDofB, t.value());
        break;
      default:
        tkc->emplace_back(t.row(), base + kDofA, -t.value());
        break;
    }
  }
}

// J pairs x with y and a with b of a node; an imported body that maps only one
// of a pair has no rotating-frame velocity for it.
void CheckRotatingPairs(const BodySpec& body) {
  const ImportedMatrices& im = *body.imported;
  std::vector<std::array<bool, kDofPerNode>> mapped(static_cast<size_t>(im.nodes),
                                                    {false, false, false, false});
  for (auto [ni, di] : im.dof_map) mapped.at(ni)[di] = true;
  for (int ni = 0; ni < im.nodes; ++ni) {
    const auto& m = mapped[ni];
    if (m[kDofX] != m[kDofY] || m[kDofA] != m[kDofB])
      throw std::invalid_argument(fmt::format(
          "body '{}': structural damping of a spinning imported body needs both x and y, and both "
          "a and b, of each node mapped (or neither); local node {} maps {}{}{}{}: the "
          "rotating-frame (circulatory) term is not defined",
          body.name, ni + 1, m[kDofX] ? "x" : "", m[kDofY] ? "y" : "", m[kDofA] ? "a" : "",
          m[kDofB] ? "b" : ""));
  }
}

SparseMatrixD FromTriplets(int n, const Triplets& t) {
  SparseMatrixD m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  m.prune(0.0);
  return m;
}
}  // namespace

RotorModel::RotorModel(RotorModelSpec spec) : spec_(std::move(spec)) {
  // Nodes.
  for (size_t b = 0; b < spec_.bodies.size(); ++b) {
    const BodySpec& body = spec_.bodies[b];
    body_first_node_.push_back(static_cast<int>(node_info_.size()));
    if (body.imported) {
      for (int i = 0; i < body.imported->nodes; ++i) {
        double z = i < static_cast<int>(body.imported->z.size()) ? body.imported->z[i] : 0.0;
        node_info_.push_back({static_cast<int>(b), z, 0.0});
      }
      continue;
    }
    if (body.sections.empty())
      throw std::invalid_argument(fmt::format("body '{}' has no sections", body.name));
    double z = body.z0;
    node_info_.push_back({static_cast<int>(b), z, body.sections.front().outer_diameter});
    for (const auto& s : body.sections) {
      const double le = s.length / s.elements;
      for (int e = 0; e < s.elements; ++e) {
        z += le;
        node_info_.push_back({static_cast<int>(b), z, s.outer_diameter});
      }
    }
  }
  const int n = dof();
  Triplets tm, tk, tc, tg, tkc;

  // Beam elements and imported bodies.
  for (size_t b = 0; b < spec_.bodies.size(); ++b) {
    const BodySpec& body = spec_.bodies[b];
    const int first = body_first_node_[b];
    const double alpha = body.mass_damping, beta = body.stiffness_damping;
    if (!(alpha >= 0.0 && beta >= 0.0 && std::isfinite(alpha) && std::isfinite(beta)))
      throw std::invalid_argument(fmt::format(
          "body '{}': damping coefficients must be finite and non-negative", body.name));
    Triplets tcb;  // C_body, for the circulatory term of a spinning body
    if (body.imported) {
      const ImportedMatrices& im = *body.imported;
      auto scatter = [&](const SparseMatrixD& a, Triplets* t) {
        for (int k = 0; k < a.outerSize(); ++k)
          for (SparseMatrixD::InnerIterator it(a, k); it; ++it) {
            auto [ni, di] = im.dof_map[it.row()];
            auto [nj, dj] = im.dof_map[it.col()];
            t->emplace_back(kDofPerNode * (first + ni) + di, kDofPerNode * (first + nj) + dj,
                            it.value());
          }
      };
      scatter(im.M, &tm);
      scatter(im.K, &tk);
      if (im.C.size() > 0) scatter(im.C, &tc);
      if (beta > 0) scatter(beta * im.K, &tcb);
      if (alpha > 0) scatter(alpha * im.M, &tcb);
      if (im.G.size() > 0 && body.spinning) scatter(im.G, &tg);
      if (body.spinning && !tcb.empty()) {
        CheckRotatingPairs(body);
        AddCirculatory(tcb, &tkc);
      }
      tc.insert(tc.end(), tcb.begin(), tcb.end());
      continue;
    }
    int node = first;
    int short_count = 0;
    double worst_ratio = 1e300;
    for (const auto& s : body.sections) {
      const MaterialSpec& mat = spec_.materials.at(s.material);
      const double le = s.length / s.elements;
      TubeSection sec{s.outer_diameter, s.inner_diameter};
      BeamMaterial bm{mat.E, mat.G, mat.density};
      ElementMatrices em = TimoshenkoBeam(le, sec, bm, body.mass_model, s.shear_coefficient);
      if (s.added_mass_per_length > 0.0) {
        const double madd = 0.5 * s.added_mass_per_length * le;
        for (int d : {0, 1, 4, 5}) em.M(d, d) += madd;
      }
      const double ratio = le / s.outer_diameter;
      if (ratio < spec_.short_element_ratio) {
        short_count += s.elements;
        worst_ratio = std::min(worst_ratio, ratio);
      }
      for (int e = 0; e < s.elements; ++e, ++node) {
        const int base = kDofPerNode * node;
        for (int r = 0; r < 8; ++r)
          for (int c = 0; c < 8; ++c) {
            if (em.M(r, c) != 0.0) tm.emplace_back(base + r, base + c, em.M(r, c));
            if (em.K(r, c) != 0.0) tk.emplace_back(base + r, base + c, em.K(r, c));
            if (beta > 0 && em.K(r, c) != 0.0)
              tcb.emplace_back(base + r, base + c, beta * em.K(r, c));
            if (alpha > 0 && em.M(r, c) != 0.0)
              tcb.emplace_back(base + r, base + c, alpha * em.M(r, c));
            if (body.spinning && em.G(r, c) != 0.0) tg.emplace_back(base + r, base + c, em.G(r, c));
          }
      }
    }
    if (body.spinning) AddCirculatory(tcb, &tkc);
    tc.insert(tc.end(), tcb.begin(), tcb.end());
    if (short_count > 0) {
      warnings_.push_back(fmt::format(
          "body '{}': {} element(s) shorter than {:.2g} of the outer diameter (shortest: {:.3g} "
          "diameters); such elements only add very high-frequency modes and worsen the "
          "conditioning of M^-1 K",
          body.name, short_count, spec_.short_element_ratio, worst_ratio));
    }
  }

  // Disks.
  for (const auto& d : spec_.disks) {
    DiskMatrices dm = RigidDisk(d.mass, d.Id, d.Ip);
    const int base = kDofPerNode * d.node;
    const bool spinning = spec_.bodies.at(node_info_.at(d.node).body).spinning;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        if (dm.M(r, c) != 0.0) tm.emplace_back(base + r, base + c, dm.M(r, c));
        if (spinning && dm.G(r, c) != 0.0) tg.emplace_back(base + r, base + c, dm.G(r, c));
      }
  }

  M_ = FromTriplets(n, tm);
  K_elements_ = FromTriplets(n, tk);
  C_elements_ = FromTriplets(n, tc);
  G_ = FromTriplets(n, tg);
  K_ = K_elements_ + SpringStiffness(spec_.springs);
  C_ = C_elements_ + SpringDamping(spec_.springs);
  Kc_ = FromTriplets(n, tkc);

  free_dofs_ = ComputeFreeDofs(spec_);
}

std::vector<int> ComputeFreeDofs(const RotorModelSpec& spec) {
  std::vector<bool> fixed(static_cast<size_t>(kDofPerNode * spec.NodeCount()), false);
  for (const auto& c : spec.constraints)
    for (int d = 0; d < kDofPerNode; ++d)
      if (c.fixed[d]) fixed[kDofPerNode * c.node + d] = true;
  int first = 0;
  for (const auto& body : spec.bodies) {
    if (body.imported) {
      std::vector<bool> mapped(static_cast<size_t>(kDofPerNode * body.imported->nodes), false);
      for (auto [ni, di] : body.imported->dof_map) mapped[kDofPerNode * ni + di] = true;
      for (size_t k = 0; k < mapped.size(); ++k)
        if (!mapped[k]) fixed[kDofPerNode * first + k] = true;
    }
    first += body.NodeCount();
  }
  std::vector<int> free;
  for (size_t i = 0; i < fixed.size(); ++i)
    if (!fixed[i]) free.push_back(static_cast<int>(i));
  return free;
}

SparseMatrixD RotorModel::SpringStiffness(const std::vector<SpringSpec>& springs) const {
  Triplets t;
  for (const auto& s : springs) AddSpring(s, false, &t);
  return FromTriplets(dof(), t);
}

SparseMatrixD RotorModel::SpringDamping(const std::vector<SpringSpec>& springs) const {
  Triplets t;
  for (const auto& s : springs) AddSpring(s, true, &t);
  return FromTriplets(dof(), t);
}

SparseMatrixD RotorModel::Restrict(const SparseMatrixD& full) const {
  std::vector<int> map(dof(), -1);
  for (size_t i = 0; i < free_dofs_.size(); ++i) map[free_dofs_[i]] = static_cast<int>(i);
  Triplets t;
  for (int k = 0; k < full.outerSize(); ++k)
    for (SparseMatrixD::InnerIterator it(full, k); it; ++it) {
      int r = map[it.row()], c = map[it.col()];
      if (r >= 0 && c >= 0) t.emplace_back(r, c, it.value());
    }
  const int nf = static_cast<int>(free_dofs_.size());
  SparseMatrixD out(nf, nf);
  out.setFromTriplets(t.begin(), t.end());
  return out;
}

Eigen::VectorXcd RotorModel::Expand(const Eigen::VectorXcd& free) const {
  Eigen::VectorXcd full = Eigen::VectorXcd::Zero(dof());
  for (size_t i = 0; i < free_dofs_.size(); ++i) full(free_dofs_[i]) = free(static_cast<long>(i));
  return full;
}

Eigen::VectorXcd RotorModel::RestrictVector(const Eigen::VectorXcd& full) const {
  Eigen::VectorXcd out(static_cast<long>(free_dofs_.size()));
  for (size_t i = 0; i < free_dofs_.size(); ++i) out(static_cast<long>(i)) = full(free_dofs_[i]);
  return out;
}

double RotorModel::BodyMass(int body) const {
  // Sum of the x-rows of M over the body's nodes equals its translational mass.
  double m = 0.0;
  for (int k = 0; k < M_.outerSize(); ++k)
    for (SparseMatrixD::InnerIterator it(M_, k); it; ++it) {
      if (it.row() % kDofPerNode != kDofX || it.col() % kDofPerNode != kDofX) continue;
      if (node_info_[it.row() / kDofPerNode].body == body &&
          node_info_[it.col() / kDofPerNode].body == body)
        m += it.value();
    }
  return m;
}

}  // namespace ambsynth
