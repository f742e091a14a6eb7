#include "ambsynth/study/study_config.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "ambsynth/rotor/matrix_import.h"
#include "ambsynth/study/bearing_config.h"
#include "ambsynth/study/config_reader.h"
#include "ambsynth/study/controller_config.h"
#include "ambsynth/study/metrics.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/system/closed_loop.h"

namespace ambsynth {

namespace fs = std::filesystem;

namespace {

std::string Dir(const SourceMark& m) {
  std::string d = fs::path(m.file).parent_path().string();
  return d.empty() ? "." : d;
}

class ModelParser {
 public:
  RotorModelSpec Parse(const ConfigNode& node) {
    MapReader r(node, "model");
    spec_.name = r.String("name", "model");
    ParseMaterials(r.Node("materials"));
    const ConfigNode& bodies = RequireSeq(r.RequiredNode("bodies"), "bodies");
    if (bodies.items().empty()) throw InputError(bodies.mark(), "model: no bodies", "bodies");
    std::set<std::string> names;
    for (const auto& b : bodies.items()) ParseBody(b, &names);
    total_nodes_ = spec_.NodeCount();
    if (const ConfigNode* n = r.Node("disks"))
      for (const auto& d : RequireSeq(*n, "disks").items()) ParseDisk(d);
    if (const ConfigNode* n = r.Node("point_masses"))
      for (const auto& d : RequireSeq(*n, "point_masses").items()) ParsePointMass(d);
    std::set<std::string> snames;
    if (const ConfigNode* n = r.Node("springs")) {
      for (const auto& s : RequireSeq(*n, "springs").items()) ParseSpring(s, &snames);
    }
    if (const ConfigNode* n = r.Node("bearings")) {
      for (const auto& b : RequireSeq(*n, "bearings").items()) ParseModelBearing(b, &snames);
    }
    if (const ConfigNode* n = r.Node("gravity")) {
      // The installation's gravity in model axes, e.g. {y: -1 gn} for a
      // horizontal machine; it loads the bearings (analysis/static_load.h).
      MapReader g(*n, "model.gravity");
      spec_.gravity = {g.Quantity("x", dim::Acceleration(), 0.0),
                       g.Quantity("y", dim::Acceleration(), 0.0)};
      if (std::hypot(spec_.gravity[0], spec_.gravity[1]) > 1000.0)
        g.Fail(g.Has("y") ? "y" : "x", "is above 100 gn: not an installation's gravity");
      g.Finish();
    }
    if (const ConfigNode* n = r.Node("constraints")) {
      for (const auto& c : RequireSeq(*n, "constraints").items()) ParseConstraint(c);
      if (ComputeFreeDofs(spec_).empty()) {
        const SourceMark* km = node.KeyMark("constraints");
        throw InputError(km ? *km : n->mark(), "model: the constraints leave no free DOF",
                         "constraints");
      }
      CheckBearingsOnFreeNodes();
    }
    r.Finish();
    return spec_;
  }

 private:
  void ParseMaterials(const ConfigNode* n) {
    if (!n) return;
    for (const auto& m : RequireSeq(*n, "materials").items()) {
      MapReader r(m, "material");
      MaterialSpec mat;
      mat.name = r.String("name");
      for (const auto& other : spec_.materials)
        if (other.name == mat.name) r.Fail("name", "duplicate material name");
      mat.E = r.Positive("E", dim::Pressure());
      mat.density = r.Positive("density", dim::Density());
      const bool has_g = r.Has("G"), has_nu = r.Has("nu");
      if (has_g && has_nu) r.Fail("G", "give either G or nu, not both");
      if (has_g) {
        mat.G = r.Positive("G", dim::Pressure());
      } else {
        const double nu = r.Quantity("nu", dim::None(), 0.3);
        if (!(nu > -1.0 && nu < 0.5)) r.Fail("nu", "Poisson's ratio must lie in (-1, 0.5)");
        mat.G = mat.E / (2.0 * (1.0 + nu));
      }
      r.Finish();
      spec_.materials.push_back(mat);
    }
  }

  int MaterialIndex(MapReader& r, const std::string& key) {
    const std::string name = r.String(key);
    std::vector<std::string> names;
    for (size_t i = 0; i < spec_.materials.size(); ++i) {
      if (spec_.materials[i].name == name) return static_cast<int>(i);
      names.push_back(spec_.materials[i].name);
    }
    std::string hint = ClosestMatch(name, names);
    r.Fail(key, fmt::format("unknown material{}", hint.empty()
                                                      ? " (define it under model.materials)"
                                                      : fmt::format("; did you mean '{}'?", hint)));
  }

  // damping: {ratio, at} | {loss_factor, at} | {alpha and/or beta} |
  // {ratio: [z1, z2], at: [f1, f2]} (schema in study_config.h).
  void ParseDamping(const ConfigNode& dn, const std::string& what, BodySpec* body) {
    MapReader dr(dn, what + ".damping");
    // Typos first, so that a misspelt key gets its hint rather than "give ...".
    for (const char* key : {"ratio", "loss_factor", "at", "alpha", "beta"}) dr.Node(key);
    dr.Finish();
    const bool has_ratio = dr.Has("ratio"), has_loss = dr.Has("loss_factor");
    const bool has_at = dr.Has("at"), has_rayleigh = dr.Has("alpha") || dr.Has("beta");
    if (has_ratio && has_loss) dr.Fail("loss_factor", "give either ratio or loss_factor, not both");
    if ((has_ratio || has_loss) && has_rayleigh)
      dr.Fail(dr.Has("alpha") ? "alpha" : "beta",
              fmt::format("give either {} with 'at' or alpha/beta, not both",
                          has_ratio ? "ratio" : "loss_factor"));
    if (!has_ratio && !has_loss && !has_rayleigh) {
      const char* forms =
          "give {ratio, at}, {loss_factor, at}, {ratio: [z1, z2], at: [f1, f2]} or alpha and/or "
          "beta";
      if (has_at) dr.Fail("at", forms);
      throw InputError(dn.mark(), fmt::format("{}: {}", dr.what(), forms), "damping",
                       dn.Describe());
    }
    if (has_rayleigh) {
      if (has_at) dr.Fail("at", "goes with ratio or loss_factor, not with alpha/beta");
      // Hz would be read as angular (2 pi / s per Hz): alpha is meant in 1/s.
      const double alpha = dr.Quantity("alpha", dim::Frequency(), 0.0);
      const double beta = dr.Quantity("beta", dim::Time(), 0.0);
      if (alpha < 0) dr.Fail("alpha", "must not be negative");
      if (beta < 0) dr.Fail("beta", "must not be negative");
      body->mass_damping = alpha;
      body->stiffness_damping = beta;
      return;
    }
    if (!has_at) dr.Fail(has_ratio ? "ratio" : "loss_factor", "needs the frequency 'at'");
    const ConfigNode& rn = *dr.Node(has_ratio ? "ratio" : "loss_factor");
    const ConfigNode& an = *dr.Node("at");
    // At the value itself, which may be a list item.
    auto fail_at = [&](const ConfigNode& n, const char* key, const char* message) {
      throw InputError(n.mark(), fmt::format("{}: {}", dr.what(), message), key, n.Describe());
    };
    auto check_ratio = [&](const ConfigNode& n, double z) {
      if (z < 0) fail_at(n, "ratio", "must not be negative");
      if (!(z < 1)) fail_at(n, "ratio", "must be below 1");
    };
    auto check_at = [&](const ConfigNode& n, double w) {
      if (!(w > 0)) fail_at(n, "at", "must be positive");
    };
    if (has_ratio && rn.IsSeq()) {
      // Rayleigh through two points: zeta_i = alpha / (2 w_i) + beta w_i / 2.
      if (rn.items().size() != 2) dr.Fail("ratio", "a list of ratios must have two entries");
      if (!an.IsSeq() || an.items().size() != 2)
        dr.Fail("at", "two ratios need two frequencies, at: [f1, f2]");
      double z[2], w[2];
      for (int i = 0; i < 2; ++i) {
        z[i] = ScalarQuantity(rn.items()[i], "ratio", dim::None());
        check_ratio(rn.items()[i], z[i]);
        w[i] = ScalarQuantity(an.items()[i], "at", dim::Frequency());
        check_at(an.items()[i], w[i]);
      }
      if (w[0] == w[1]) dr.Fail("at", "the two frequencies must differ");
      const double den = w[1] * w[1] - w[0] * w[0];
      const double alpha = 2.0 * w[0] * w[1] * (z[0] * w[1] - z[1] * w[0]) / den;
      const double beta = 2.0 * (z[1] * w[1] - z[0] * w[0]) / den;
      if (alpha < 0 || beta < 0)
        dr.Fail("ratio",
                fmt::format("gives a negative Rayleigh {} ({:.4g}): the ratio at the higher "
                            "frequency over that at the lower must lie between f_lo / f_hi and "
                            "f_hi / f_lo",
                            alpha < 0 ? "alpha" : "beta", alpha < 0 ? alpha : beta));
      body->mass_damping = alpha;
      body->stiffness_damping = beta;
      return;
    }
    if (rn.IsSeq()) dr.Fail("loss_factor", "expected a single value");
    if (an.IsSeq()) dr.Fail("at", "one frequency goes with one ratio or loss factor");
    const double at = dr.Quantity("at", dim::Frequency());
    if (has_ratio) {
      const double zeta = dr.Quantity("ratio", dim::None());
      check_ratio(rn, zeta);
      check_at(an, at);
      body->stiffness_damping = 2.0 * zeta / at;
    } else {
      // A loss factor eta is hysteretic (frequency-independent); ambsynth takes
      // its equivalent viscous damping at `at`, zeta = eta / 2 there.
      const double eta = dr.Quantity("loss_factor", dim::None());
      if (eta < 0) dr.Fail("loss_factor", "must not be negative");
      if (!(eta < 2))
        dr.Fail("loss_factor", "must be below 2 (an equivalent damping ratio below 1)");
      check_at(an, at);
      body->stiffness_damping = eta / at;
    }
  }

  void ParseBody(const ConfigNode& b, std::set<std::string>* names) {
    MapReader r(b, "body");
    BodySpec body;
    body.name = r.String("name");
    if (!names->insert(body.name).second) r.Fail("name", "duplicate body name");
    const std::string what = fmt::format("body '{}'", body.name);
    body.spinning = r.Bool("spinning", false);
    body.mass_model = r.Choice("mass", {"consistent", "lumped"}, "consistent") == "lumped"
                          ? MassModel::kLumped
                          : MassModel::kConsistent;
    body.z0 = r.Quantity("z0", dim::Length(), 0.0);
    if (const ConfigNode* dn = r.Node("damping")) ParseDamping(*dn, what, &body);
    const ConfigNode* sections = r.Node("sections");
    const ConfigNode* imp = r.Node("import");
    if (sections && imp) r.Fail("import", "a body has either sections or import, not both");
    if (!sections && !imp)
      throw InputError(b.mark(), fmt::format("{}: needs 'sections' or 'import'", what), "sections");
    if (sections) {
      for (const auto& s : RequireSeq(*sections, "sections").items()) {
        MapReader sr(s, what + " section");
        SectionSpec sec;
        sec.length = sr.Positive("length", dim::Length());
        sec.outer_diameter = sr.Positive("outer_diameter", dim::Length());
        sec.inner_diameter = sr.NonNegative("inner_diameter", dim::Length(), 0.0);
        if (sec.inner_diameter >= sec.outer_diameter)
          sr.Fail("inner_diameter", "must be smaller than outer_diameter");
        sec.material = MaterialIndex(sr, "material");
        sec.elements = sr.Int("elements", 1);
        if (sec.elements < 1) sr.Fail("elements", "must be at least 1");
        if (sec.elements > 100000) sr.Fail("elements", "is unreasonably large");
        sec.shear_coefficient = sr.Quantity("shear_coefficient", dim::None(), 0.0);
        if (sec.shear_coefficient < 0) sr.Fail("shear_coefficient", "must not be negative");
        sec.added_mass_per_length =
            sr.NonNegative("added_mass_per_length", dim::Mass() / dim::Length(), 0.0);
        sr.Finish();
        body.sections.push_back(sec);
      }
      if (body.sections.empty())
        throw InputError(sections->mark(), fmt::format("{}: no sections", what), "sections");
    } else {
      MapReader ir(*imp, what + " import");
      ImportedMatrices im;
      const std::string dir = Dir(imp->mark());
      auto read = [&](const std::string& key, bool required) -> SparseMatrixD {
        if (!required && !ir.Has(key)) {
          ir.Node(key);
          return SparseMatrixD();
        }
        std::string p = ir.String(key);
        if (fs::path(p).is_relative()) p = (fs::path(dir) / p).lexically_normal().string();
        try {
          return ReadMatrixMarket(p);
        } catch (const std::invalid_argument& e) {
          ir.Fail(key, e.what());
        }
      };
      im.M = read("M", true);
      im.K = read("K", true);
      im.C = read("C", false);
      im.G = read("G", false);
      std::string mp = ir.String("dof_map");
      if (fs::path(mp).is_relative()) mp = (fs::path(dir) / mp).lexically_normal().string();
      try {
        im.dof_map = ReadDofMap(mp, &im.nodes);
      } catch (const std::invalid_argument& e) {
        ir.Fail("dof_map", e.what());
      }
      if (const ConfigNode* zn = ir.Node("z"))
        for (const auto& z : RequireSeq(*zn, "z").items())
          im.z.push_back(ScalarQuantity(z, "z", dim::Length()));
      ir.Finish();
      const long n = static_cast<long>(im.dof_map.size());
      auto check = [&](const SparseMatrixD& m, const char* key) {
        if (m.size() == 0) return;
        if (m.rows() != n || m.cols() != n)
          ir.Fail(key, fmt::format("matrix is {}x{} but the DOF map has {} rows", m.rows(),
                                   m.cols(), n));
      };
      check(im.M, "M");
      check(im.K, "K");
      check(im.C, "C");
      check(im.G, "G");
      body.imported = std::move(im);
    }
    r.Finish();
    spec_.bodies.push_back(std::move(body));
  }

  int NodeRef(const ConfigNode& n, const std::string& key) {
    const int v = ScalarInt(n, key);
    if (v < 1 || v > total_nodes_)
      throw InputError(
          n.mark(),
          fmt::format("node number out of range (the model has nodes 1-{})", total_nodes_), key,
          n.scalar());
    return v - 1;
  }
  int NodeRef(MapReader& r, const std::string& key) { return NodeRef(r.RequiredNode(key), key); }

  void ParseDisk(const ConfigNode& d) {
    MapReader r(d, "disk");
    DiskSpec disk;
    disk.node = NodeRef(r, "node");
    if (r.Has("material")) {
      const int mat = MaterialIndex(r, "material");
      const double od = r.Positive("outer_diameter", dim::Length());
      const double id = r.NonNegative("inner_diameter", dim::Length(), 0.0);
      if (id >= od) r.Fail("inner_diameter", "must be smaller than outer_diameter");
      const double w = r.Positive("width", dim::Length());
      const double rho = spec_.materials[mat].density;
      disk.mass = rho * 3.14159265358979323846 / 4.0 * (od * od - id * id) * w;
      disk.Ip = disk.mass * (od * od + id * id) / 8.0;
      disk.Id = disk.Ip / 2.0 + disk.mass * w * w / 12.0;
    } else {
      disk.mass = r.NonNegative("mass", dim::Mass(), 0.0);
      disk.Id = r.NonNegative("Id", dim::Inertia(), 0.0);
      disk.Ip = r.NonNegative("Ip", dim::Inertia(), 0.0);
      if (disk.mass == 0 && disk.Id == 0 && disk.Ip == 0)
        throw InputError(d.mark(), "disk: give mass/Id/Ip or a material and geometry", "mass");
    }
    r.Finish();
    spec_.disks.push_back(disk);
  }

  void ParsePointMass(const ConfigNode& d) {
    MapReader r(d, "point mass");
    DiskSpec disk;
    disk.node = NodeRef(r, "node");
    disk.mass = r.Positive("mass", dim::Mass());
    r.Finish();
    spec_.disks.push_back(disk);
  }

  void ParseSpring(const ConfigNode& s, std::set<std::string>* names) {
    MapReader r(s, "spring");
    SpringSpec sp;
    sp.name = r.String("name", fmt::format("spring{}", spec_.springs.size() + 1));
    if (!names->insert(sp.name).second) r.Fail("name", "duplicate spring name");
    sp.node_i = NodeRef(r, "node");
    if (const ConfigNode* to = r.Node("to")) {
      if (to->IsScalar() && to->scalar() == "ground") {
        sp.node_j = -1;
      } else {
        sp.node_j = NodeRef(*to, "to");
        if (sp.node_j == sp.node_i) r.Fail("to", "a spring cannot connect a node to itself");
      }
    }
    auto matrix = [&](const char* iso, const char* pre, const Dimension& d) {
      Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
      const std::string p(pre);
      const bool any_comp =
          r.Has(p + "xx") || r.Has(p + "yy") || r.Has(p + "xy") || r.Has(p + "yx");
      if (r.Has(iso) && any_comp)
        r.Fail(iso, fmt::format("give '{}' or its components, not both", iso));
      const double v = r.Quantity(iso, d, 0.0);
      m(0, 0) = r.Quantity(p + "xx", d, v);
      m(1, 1) = r.Quantity(p + "yy", d, v);
      m(0, 1) = r.Quantity(p + "xy", d, 0.0);
      m(1, 0) = r.Quantity(p + "yx", d, 0.0);
      return m;
    };
    sp.k = matrix("k", "k", dim::Stiffness());
    sp.c = matrix("c", "c", dim::Damping());
    sp.k_tilt = r.Quantity("k_tilt", dim::RotStiffness(), 0.0);
    sp.c_tilt = r.Quantity("c_tilt", dim::RotDamping(), 0.0);
    r.Finish();
    spec_.springs.push_back(sp);
  }

  // A magnetic bearing; with an equivalent PD law it also becomes a spring of
  // the same name (so open-loop analyses and the UCS map see it).
  void ParseModelBearing(const ConfigNode& b, std::set<std::string>* names) {
    NodeResolver resolve = [this](const ConfigNode& v, const std::string& key) {
      return NodeRef(v, key);
    };
    BearingSpec bs = ParseBearing(b, resolve, true);
    if (!names->insert(bs.name).second) {
      const ConfigNode* n = b.Find("name");
      throw InputError(n ? n->mark() : b.mark(),
                       "bearing: name already used by a spring or bearing", "name", bs.name);
    }
    if (bs.equivalent_pd) {
      const Actuator act(bs.actuator);
      const EquivalentStiffness ex =
          EquivalentPdStiffness(act, bs.amplifier, bs.sensor_x, *bs.equivalent_pd);
      const EquivalentStiffness ey =
          EquivalentPdStiffness(act, bs.amplifier, bs.sensor_y, *bs.equivalent_pd);
      const double ca = std::cos(bs.frame_angle), sa = std::sin(bs.frame_angle);
      Eigen::Matrix2d rot;
      rot << ca, -sa, sa, ca;  // bearing axes in model coordinates (columns)
      SpringSpec sp;
      sp.name = bs.name;
      sp.node_i = bs.rotor_node;
      sp.node_j = bs.stator_node;
      sp.k = rot * Eigen::Vector2d(ex.k, ey.k).asDiagonal() * rot.transpose();
      sp.c = rot * Eigen::Vector2d(ex.c, ey.c).asDiagonal() * rot.transpose();
      spec_.springs.push_back(sp);
    }
    bearings_.push_back(std::move(bs));
    const ConfigNode* rn = b.Find("rotor_node");
    bearing_marks_.push_back(rn ? rn->mark() : b.mark());
  }

  // A bearing (or its sensor) on a node whose x and y are both constrained
  // acts on, or measures, nothing: its loop would be silently open. One
  // constrained direction is left alone (a planar model may fix y).
  void CheckBearingsOnFreeNodes() const {
    const auto fixed_xy = [&](int node) {
      bool x = false, y = false;
      for (const auto& c : spec_.constraints)
        if (c.node == node) {
          x = x || c.fixed[0];
          y = y || c.fixed[1];
        }
      return x && y;
    };
    for (size_t i = 0; i < bearings_.size(); ++i) {
      const BearingSpec& b = bearings_[i];
      if (fixed_xy(b.rotor_node))
        throw InputError(bearing_marks_[i],
                         fmt::format("bearing '{}': its rotor node {} has x and y constrained "
                                     "(model.constraints), so the actuator would act on nothing",
                                     b.name, b.rotor_node + 1),
                         "rotor_node", std::to_string(b.rotor_node + 1));
      for (const SensorSpec* sn : {&b.sensor_x, &b.sensor_y})
        if (sn->node >= 0 && fixed_xy(sn->node))
          throw InputError(bearing_marks_[i],
                           fmt::format("bearing '{}': its sensor node {} has x and y constrained "
                                       "(model.constraints), so the sensor would measure nothing",
                                       b.name, sn->node + 1),
                           "node", std::to_string(sn->node + 1));
    }
  }

  void ParseConstraint(const ConfigNode& c) {
    MapReader r(c, "constraint");
    ConstraintSpec cs;
    cs.node = NodeRef(r, "node");
    const bool has_type = r.Has("type"), has_dofs = r.Has("dofs");
    if (has_type == has_dofs) {
      throw InputError(c.mark(), "constraint: give exactly one of 'type' or 'dofs'", "type");
    }
    if (has_type) {
      const std::string t = r.Choice("type", {"pinned", "fixed"}, "pinned");
      cs.fixed = {true, true, t == "fixed", t == "fixed"};
    } else {
      for (const auto& d : RequireSeq(r.RequiredNode("dofs"), "dofs").items()) {
        const std::string s = ScalarString(d, "dofs");
        const std::vector<std::string> names = {"x", "y", "a", "b"};
        auto it = std::find(names.begin(), names.end(), s);
        if (it == names.end())
          throw InputError(d.mark(), "constraint: unknown dof (expected x, y, a or b)", "dofs", s);
        cs.fixed[it - names.begin()] = true;
      }
    }
    r.Finish();
    spec_.constraints.push_back(cs);
  }

  RotorModelSpec spec_;
  int total_nodes_ = 0;
  std::vector<SourceMark> bearing_marks_;  // of each bearing's rotor_node

 public:
  std::vector<BearingSpec> bearings_;
};

}  // namespace

RotorModelSpec ParseRotorModel(const ConfigNode& node, std::vector<BearingSpec>* bearings) {
  ModelParser p;
  RotorModelSpec spec = p.Parse(node);
  if (bearings) *bearings = std::move(p.bearings_);
  return spec;
}

Study ParseStudy(const ConfigNode& root, const std::string& file) {
  const OverrideReads reads;  // the user's bare numbers become input warnings
  Study st;
  st.file = file;
  if (root.IsNull()) throw InputError(SourceMark{file, 1, 1}, "study file is empty", "", file);
  MapReader r(root, "study file");
  {
    MapReader s(r.RequiredNode("study"), "study");
    st.name = s.String("name");
    if (st.name.empty() || st.name.find_first_of("/\\ ") != std::string::npos)
      s.Fail("name", "must be a non-empty name without spaces or slashes");
    st.description = s.String("description", "");
    s.Finish();
  }
  st.model = ParseRotorModel(r.RequiredNode("model"), &st.bearings);
  {
    ConfigNode structure = r.RequiredNode("model");
    if (structure.IsMap()) structure.Erase("bearings");
    st.structure_key = CanonicalText(structure);
  }
  if (const ConfigNode* n = r.Node("controllers")) {
    st.controllers = ParseControllers(*n, st.bearings);
    // The sampled-data loop has one clock: either every axis is digital at one
    // sample rate or none is.
    for (size_t j = 1; j < st.controllers.size(); ++j)
      if (st.controllers[j].digital.sample_rate_hz != st.controllers[0].digital.sample_rate_hz)
        throw InputError(n->mark(),
                         fmt::format("controllers: every bearing axis must share one digital "
                                     "sample rate (axis 1: {} Hz, axis {}: {} Hz; 0 = analog)",
                                     st.controllers[0].digital.sample_rate_hz, j + 1,
                                     st.controllers[j].digital.sample_rate_hz),
                         "digital");
  }
  // Disturbances (and the controllers above) depend on the model and
  // bearings only; parsed before the analyses, whose modules use them
  // (study/analysis_module.h).
  if (const ConfigNode* n = r.Node("disturbances")) {
    st.disturbances = ParseDisturbances(*n, st.model, st.bearings);
  }
  if (const ConfigNode* n = r.Node("numerics")) {
    MapReader nr(*n, "numerics");
    st.numerics.modes = nr.Int("modes", 0);
    if (st.numerics.modes < 0) nr.Fail("modes", "must not be negative");
    st.numerics.check_modes = nr.Int("check_modes", 0);
    if (st.numerics.check_modes < 0) nr.Fail("check_modes", "must not be negative");
    if (st.numerics.modes > 0 && st.numerics.check_modes > st.numerics.modes)
      nr.Fail("check_modes", "must not exceed 'modes'");
    const double shift = nr.Quantity("modal_shift", dim::Frequency(), 0.0);
    st.numerics.closed_loop_check_modes = nr.Int("closed_loop_check_modes", 0);
    if (st.numerics.closed_loop_check_modes < 0)
      nr.Fail("closed_loop_check_modes", "must not be negative");
    if (st.numerics.closed_loop_check_modes > 0 &&
        st.numerics.closed_loop_check_modes <= st.numerics.modes)
      nr.Fail("closed_loop_check_modes",
              "must exceed 'modes' (the check is a finer level, so that it covers every "
              "retained mode)");
    st.numerics.modal_shift = shift * shift;
    st.numerics.refine = nr.Bool("refine", true);
    st.numerics.sampled_data_delay_model =
        nr.Choice("sampled_data", {"exact", "delay_model"}, "exact") == "delay_model";
    st.model.short_element_ratio = nr.Positive("short_element_ratio", dim::None(), 0.25);
    nr.Finish();
  }
  const ConfigNode& an = r.RequiredNode("analyses");
  MapReader ar(an, "analyses");
  if (const ConfigNode* n = ar.Node("modal")) {
    MapReader m(*n, "analyses.modal");
    st.modal.enabled = true;
    if (m.Has("speed") && m.Has("speeds")) m.Fail("speeds", "give 'speed' or 'speeds', not both");
    if (const ConfigNode* sp = m.Node("speed")) {
      st.modal.speeds = {ScalarQuantity(*sp, "speed", dim::Frequency())};
    } else if (const ConfigNode* sp2 = m.Node("speeds")) {
      st.modal.speeds = ParseGrid(*sp2, "speeds", dim::Frequency(), "analyses.modal");
    } else {
      st.modal.speeds = {0.0};
    }
    for (double w : st.modal.speeds)
      if (w < 0) m.Fail(m.Has("speed") ? "speed" : "speeds", "speeds must not be negative");
    st.modal.max_frequency_hz = m.Positive("max_frequency", dim::Frequency(), 0.0) / (2 * kPi);
    st.modal.shapes = m.Bool("shapes", true);
    m.Finish();
  }
  if (const ConfigNode* n = ar.Node("campbell")) {
    MapReader c(*n, "analyses.campbell");
    st.campbell.enabled = true;
    st.campbell.speeds =
        ParseGrid(c.RequiredNode("speeds"), "speeds", dim::Frequency(), "analyses.campbell");
    if (st.campbell.speeds.front() < 0) c.Fail("speeds", "speeds must not be negative");
    st.campbell.max_frequency_hz = c.Positive("max_frequency", dim::Frequency()) / (2 * kPi);
    st.campbell.mac_threshold = c.Quantity("mac_threshold", dim::None(), 0.5);
    if (!(st.campbell.mac_threshold > 0 && st.campbell.mac_threshold < 1))
      c.Fail("mac_threshold", "must lie in (0, 1)");
    c.Finish();
  }
  if (const ConfigNode* n = ar.Node("critical_speeds")) {
    MapReader c(*n, "analyses.critical_speeds");
    st.critical_speeds.enabled = true;
    if (const ConfigNode* h = c.Node("harmonics")) {
      for (const auto& item : RequireSeq(*h, "harmonics").items()) {
        const int v = ScalarInt(item, "harmonics");
        if (v < 1)
          throw InputError(item.mark(), "harmonics must be positive integers", "harmonics",
                           item.scalar());
        st.critical_speeds.harmonics.push_back(v);
      }
    } else {
      st.critical_speeds.harmonics = {1};
    }
    c.Finish();
  }
  // The analysis modules (study/analysis_module.h), in registry order.
  for (const AnalysisModule* m : AnalysisModules())
    if (const ConfigNode* n = ar.Node(std::string(m->name())))
      st.modules.push_back({m, m->Parse(*n, st)});
  if (const ConfigNode* n = ar.Node("closed_loop")) {
    MapReader c(*n, "analyses.closed_loop");
    st.closed_loop.enabled = true;
    st.closed_loop.speeds =
        ParseGrid(c.RequiredNode("speeds"), "speeds", dim::Frequency(), "analyses.closed_loop");
    if (st.closed_loop.speeds.front() < 0) c.Fail("speeds", "speeds must not be negative");
    if (c.Has("band")) {
      st.closed_loop.band_hz = c.Quantity("band", dim::Frequency()) / (2 * kPi);
      if (!(st.closed_loop.band_hz > 0)) c.Fail("band", "must be positive");
    }
    st.closed_loop.count = c.Choice("verdict", {"eigen", "count"}, "eigen") == "count";
    st.closed_loop.mac_threshold = c.Quantity("mac_threshold", dim::None(), 0.5);
    if (!(st.closed_loop.mac_threshold > 0 && st.closed_loop.mac_threshold < 1))
      c.Fail("mac_threshold", "must lie in (0, 1)");
    if (const ConfigNode* ex = c.Node("exclude")) {
      for (const auto& item : RequireSeq(*ex, "exclude").items()) {
        MapReader er(item, "analyses.closed_loop.exclude");
        ModeExclusion e;
        e.above_hz = er.NonNegative("above", dim::Frequency(), 0.0) / (2 * kPi);
        e.below_hz = er.NonNegative("below", dim::Frequency(), 0.0) / (2 * kPi);
        e.label = er.String("label", "");
        if (!er.Has("reason"))
          throw InputError(item.mark(),
                           "analyses.closed_loop.exclude: an exclusion needs a 'reason' (what "
                           "makes these modes irrelevant to the verdict)",
                           "reason");
        e.reason = er.String("reason");
        if (e.reason.find_first_not_of(" \t") == std::string::npos)
          er.Fail("reason", "must not be empty");
        const double db = er.Quantity("max_loop_gain_db", dim::None(), -6.0);
        if (!std::isfinite(db) || db > 0)
          er.Fail("max_loop_gain_db",
                  "must be at most 0 dB (a mode is gain-stabilised when |L| stays below 1)");
        e.max_loop_gain = std::pow(10.0, db / 20.0);
        if (!er.Has("above") && !er.Has("below") && e.label.empty())
          throw InputError(item.mark(),
                           "analyses.closed_loop.exclude: give a frequency range (above, below) "
                           "and/or a label",
                           "above");
        if (e.below_hz > 0 && !(e.below_hz > e.above_hz)) er.Fail("below", "must exceed 'above'");
        er.Finish();
        st.closed_loop.exclusions.push_back(e);
      }
      if (st.closed_loop.count && !st.closed_loop.exclusions.empty())
        c.Fail("exclude",
               "exclusions need each mode's loop gain, which the counted verdict (verdict: count) "
               "does not compute; use verdict: eigen");
    }
    c.Finish();
  }
  if (const ConfigNode* n = ar.Node("sensitivity")) {
    MapReader c(*n, "analyses.sensitivity");
    st.sensitivity.enabled = true;
    if (c.Has("speed")) {
      st.sensitivity.speed = c.Quantity("speed", dim::Frequency());
      if (st.sensitivity.speed < 0) c.Fail("speed", "must not be negative");
    }
    if (const ConfigNode* f = c.Node("frequencies")) {
      st.sensitivity.frequencies =
          ParseGrid(*f, "frequencies", dim::Frequency(), "analyses.sensitivity");
      if (!(st.sensitivity.frequencies.front() > 0))
        c.Fail("frequencies", "frequencies must be positive");
    }
    if (const ConfigNode* ps = c.Node("peak_speeds")) {
      st.sensitivity.peak_speeds =
          ParseGrid(*ps, "peak_speeds", dim::Frequency(), "analyses.sensitivity");
      for (double w : st.sensitivity.peak_speeds)
        if (w < 0) c.Fail("peak_speeds", "speeds must not be negative");
    }
    c.Finish();
  }
  if (const ConfigNode* n = ar.Node("harmonic_response")) {
    MapReader c(*n, "analyses.harmonic_response");
    HarmonicResponseOptions& o = st.harmonic_response.options;
    st.harmonic_response.enabled = true;
    o.speeds = ParseGrid(c.RequiredNode("speeds"), "speeds", dim::Frequency(),
                         "analyses.harmonic_response");
    if (o.speeds.front() < 0) c.Fail("speeds", "speeds must not be negative");
    if (c.Has("clearance")) {
      o.clearance = c.Quantity("clearance", dim::Length());
      if (!(o.clearance > 0)) c.Fail("clearance", "must be positive");
    }
    if (const ConfigNode* nn = c.Node("nodes")) {
      // Response nodes: a node number (1-based), or {node, name, clearance}.
      const int total = st.model.NodeCount();
      for (const auto& item : RequireSeq(*nn, "nodes").items()) {
        ResponseNode rn;
        int node = 0;
        if (item.IsMap()) {
          MapReader nr(item, "analyses.harmonic_response.nodes");
          node = nr.Int("node");
          rn.name = nr.String("name", "");
          rn.clearance = nr.NonNegative("clearance", dim::Length(), 0.0);
          nr.Finish();
        } else {
          node = ScalarInt(item, "nodes");
        }
        if (node < 1 || node > total)
          throw InputError(item.mark(),
                           fmt::format("node {} is not a node of the model (1..{})", node, total),
                           "nodes", item.Describe());
        rn.node = node - 1;
        if (rn.name.empty()) rn.name = fmt::format("node{}", node);
        for (const auto& other : o.nodes)
          if (other.name == rn.name)
            throw InputError(item.mark(), "duplicate response node name", "nodes", rn.name);
        o.nodes.push_back(rn);
      }
    }
    if (const ConfigNode* orr = c.Node("operating_range")) {
      MapReader rr(*orr, "analyses.harmonic_response.operating_range");
      o.min_operating_speed = rr.Positive("from", dim::Frequency());
      o.max_operating_speed = rr.Positive("to", dim::Frequency());
      if (!(o.max_operating_speed >= o.min_operating_speed))
        rr.Fail("to", "must not be below 'from'");
      rr.Finish();
    }
    if (const ConfigNode* z = c.Node("zones")) {
      const auto& items = RequireSeq(*z, "zones").items();
      if (items.size() != 3) c.Fail("zones", "give three ratios (A/B, B/C, C/D boundaries)");
      for (int i = 0; i < 3; ++i) {
        o.zones[i] = ScalarQuantity(items[i], "zones", dim::None());
        if (!(o.zones[i] > 0) || (i > 0 && !(o.zones[i] > o.zones[i - 1])))
          throw InputError(items[i].mark(), "zones must be positive and ascending", "zones",
                           items[i].scalar());
      }
    }
    c.Finish();
  }
  ar.Finish();
  if (const ConfigNode* n = r.Node("sweep")) {
    st.sweep = ParseSweep(*n);
  }
  if (const ConfigNode* n = r.Node("optimize")) {
    st.optimize = ParseOptimize(*n);
    if (st.sweep.enabled) {
      const SourceMark* km = root.KeyMark("optimize");
      throw InputError(km ? *km : n->mark(), "a study has a sweep or an optimize block, not both",
                       "optimize");
    }
  }
  if (const ConfigNode* n = r.Node("fit")) {
    st.fit = ParseFit(*n, file);
    if (st.sweep.enabled || st.optimize.enabled) {
      const SourceMark* km = root.KeyMark("fit");
      throw InputError(km ? *km : n->mark(),
                       "a study has one of the sweep, optimize and fit blocks, not several", "fit");
    }
  }
  if (st.harmonic_response.enabled) {
    const SourceMark* km = an.KeyMark("harmonic_response");
    if (st.disturbances.empty())
      throw InputError(km ? *km : an.mark(),
                       "analyses.harmonic_response needs `disturbances` (imbalance or runout)",
                       "harmonic_response");
    if (st.harmonic_response.options.clearance <= 0)
      for (const auto& b : st.bearings)
        if (!(b.catcher_clearance > 0))
          throw InputError(
              km ? *km : an.mark(),
              fmt::format("analyses.harmonic_response: bearing '{}' has no catcher_clearance; give "
                          "one there or `clearance` here",
                          b.name),
              "harmonic_response");
  }
  std::vector<std::string> loop_analyses = {"closed_loop", "sensitivity", "harmonic_response"};
  for (const ModuleAnalysis& m : st.modules)
    if (m.module->stage() == AnalysisStage::kClosedLoop)
      loop_analyses.emplace_back(m.module->name());
  for (const std::string& key : loop_analyses) {
    if (an.Find(key) && st.controllers.empty()) {
      const SourceMark* km = an.KeyMark(key);
      throw InputError(km ? *km : an.mark(),
                       fmt::format("analyses.{} needs `controllers` (and model bearings)", key),
                       key);
    }
  }
  if (st.sensitivity.enabled && st.sensitivity.speed < 0)
    st.sensitivity.speed = st.closed_loop.enabled ? st.closed_loop.speeds.back() : 0.0;
  if (st.sensitivity.enabled && st.sensitivity.frequencies.empty()) {
    // Default: 1 Hz to twice the band (every controller pole and zero), at most
    // the Nyquist frequency of a digital controller; 400 log-spaced points.
    double top = 2.0 * (st.closed_loop.band_hz > 0
                            ? st.closed_loop.band_hz
                            : DefaultStabilityBandHz(st.controllers, MaxClosedLoopSpeed(st)));
    for (const auto& c : st.controllers)
      if (c.digital.enabled()) top = std::min(top, 0.5 * c.digital.sample_rate_hz);
    for (int i = 0; i < 400; ++i)
      st.sensitivity.frequencies.push_back(2 * kPi * std::pow(top, i / 399.0));
  }
  if (st.critical_speeds.enabled && !st.campbell.enabled) {
    const SourceMark* km = an.KeyMark("critical_speeds");
    throw InputError(km ? *km : an.mark(),
                     "analyses.critical_speeds needs analyses.campbell (its speed range)",
                     "critical_speeds");
  }
  if (!st.modal.enabled && !st.campbell.enabled && st.modules.empty() && !st.closed_loop.enabled &&
      !st.sensitivity.enabled && !st.harmonic_response.enabled) {
    std::string names = "modal, campbell, closed_loop, sensitivity, harmonic_response";
    for (const AnalysisModule* m : AnalysisModules()) names += fmt::format(", {}", m->name());
    throw InputError(an.mark(), fmt::format("analyses: nothing to run (give one of {})", names),
                     "analyses");
  }
  r.Finish();
  // Objective, constraint, Pareto and fit metric names against what the
  // analyses give (a typo would otherwise run every evaluation for nothing).
  CheckMetricNames(st);
  st.input_warnings = BareNumberWarnings(reads.reads());
  return st;
}

Study LoadStudy(const std::string& path, const std::vector<std::string>& overrides) {
  ConfigNode root = LoadConfigFile(path);
  for (const auto& o : overrides) ApplyOverride(&root, o);
  return ParseStudy(root, path);
}

}  // namespace ambsynth
