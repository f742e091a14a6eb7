#include "ambsynth/analysis/harmonic_response.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace ambsynth {

namespace {
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
using cd = std::complex<double>;
const char* kAxis[2] = {"x", "y"};

double Major(cd X, cd Y) {
  const cd j(0.0, 1.0);
  return 0.5 * (std::abs(X + j * Y) + std::abs(X - j * Y));
}
}  // namespace

HarmonicSummary SummariseHarmonic(const HarmonicResponseResult& r,
                                  const std::vector<double>& speeds) {
  HarmonicSummary h;
  h.speeds = static_cast<int>(speeds.size());
  std::set<double> invalid;
  for (const auto& v : r.voltage)
    if (!v.valid) invalid.insert(v.speed);
  h.invalid_speeds = static_cast<int>(invalid.size());
  for (const auto& v : r.voltage) {
    if (!v.valid) continue;
    h.voltage_peak_max = std::max(h.voltage_peak_max, v.peak);
    if (std::isfinite(v.margin) && v.margin < h.voltage_margin_min) {
      h.voltage_margin_min = v.margin;
      h.voltage_margin_speed = v.speed;
      h.voltage_margin_at = v.bearing + "." + v.axis;
    }
  }
  for (const auto& c : r.current) {
    if (!c.valid) continue;
    h.current_peak_max = std::max(h.current_peak_max, c.peak_current);
    if (c.current_limit > 0)
      h.current_margin_min = std::min(h.current_margin_min, c.current_margin);
    if (c.load_capacity > 0 && std::isfinite(c.load_capacity))
      h.force_demand_ratio_max =
          std::max(h.force_demand_ratio_max, c.force_demand / c.load_capacity);
  }
  for (const auto& d : r.displacement)
    if (d.valid && std::isfinite(d.ratio)) {
      h.displacement_ratio_max = std::max(h.displacement_ratio_max, d.ratio);
      h.displacement_zone_worst = std::max(h.displacement_zone_worst, d.zone);
    }
  return h;
}

void MarkInvalidSpeeds(HarmonicResponseResult* r,
                       const std::vector<std::pair<double, bool>>& stable_at) {
  const auto bad = [&](double w) {
    for (const auto& [s, ok] : stable_at)
      if (s == w && !ok) return true;
    return false;
  };
  for (auto& x : r->rows) x.valid = !bad(x.speed);
  for (auto& x : r->waterfall) x.valid = !bad(x.speed);
  for (auto& x : r->voltage) x.valid = !bad(x.speed);
  for (auto& x : r->current) x.valid = !bad(x.speed);
  for (auto& x : r->displacement) x.valid = !bad(x.speed);
  for (auto& x : r->unbalance) x.valid = !bad(x.speed);
}

std::vector<Api617Peak> Api617Peaks(const std::string& location, const std::vector<double>& speeds,
                                    const std::vector<double>& a, double min_speed,
                                    double max_speed) {
  std::vector<Api617Peak> out;
  const size_t n = std::min(speeds.size(), a.size());
  const bool range = max_speed > 0.0;
  for (size_t i = 1; i + 1 < n; ++i) {
    if (!(a[i] > a[i - 1] && a[i] >= a[i + 1])) continue;
    Api617Peak p;
    p.location = location;
    // Vertex of the parabola through the three points (uneven spacing).
    const double x0 = speeds[i - 1], x1 = speeds[i], x2 = speeds[i + 1];
    const double y0 = a[i - 1], y1 = a[i], y2 = a[i + 1];
    const double d0 = (y1 - y0) / (x1 - x0), d1 = (y2 - y1) / (x2 - x1);
    const double c2 = (d1 - d0) / (x2 - x0);  // second divided difference
    p.speed = x1;
    p.amplitude = y1;
    if (c2 < 0.0) {
      const double xv = 0.5 * (x0 + x1) - d0 / (2.0 * c2);
      if (xv > x0 && xv < x2) {
        p.speed = xv;
        p.amplitude = y1 + (xv - x1) * (d0 + c2 * (xv - x0));
        p.amplitude = std::max(p.amplitude, y1);
      }
    }
    const double half = p.amplitude / std::sqrt(2.0);
    // Half-power speeds: the first crossings below half on either side,
    // within the peak's own flanks: a search that reaches a valley (the
    // response rising again, towards a neighbouring peak) before falling to
    // half stops there, since a crossing beyond it would belong to another
    // peak's band (and widen this one's: an AF too low, which is not
    // conservative).
    for (size_t j = i; j-- > 0;) {
      if (a[j] < half) {
        p.n1 = speeds[j] + (half - a[j]) * (speeds[j + 1] - speeds[j]) / (a[j + 1] - a[j]);
        break;
      }
      if (a[j] > a[j + 1]) break;  // a valley at j + 1
    }
    for (size_t j = i + 1; j < n; ++j) {
      if (a[j] < half) {
        p.n2 = speeds[j - 1] + (a[j - 1] - half) * (speeds[j] - speeds[j - 1]) / (a[j - 1] - a[j]);
        break;
      }
      if (a[j] > a[j - 1]) break;  // a valley at j - 1
    }
    if (std::isfinite(p.n1) && std::isfinite(p.n2)) {
      p.amplification_factor = p.speed / (p.n2 - p.n1);
      for (size_t j = 0; j < n; ++j)
        if (speeds[j] > p.n1 && speeds[j] < p.n2) ++p.band_speeds;
      p.resolved = p.band_speeds >= kApi617MinBandSpeeds;
    } else {
      p.note =
          "no half-power point on one side (the response rises again towards another peak or "
          "the grid ends before falling to 0.707 of this one): AF undetermined; judged against "
          "the largest margin any AF requires";
    }
    const double af = p.amplification_factor;
    if (!std::isfinite(af) || !p.resolved) {
      if (std::isfinite(af))
        p.note = fmt::format(
            "under-resolved: {} grid speed(s) inside the half-power band ({} needed); the AF is "
            "a lower bound: refine the speed grid near {:.0f} rpm",
            p.band_speeds, kApi617MinBandSpeeds, p.speed * 60.0 / kTwoPi);
      if (range) {
        // Met only against the largest requirement of any AF.
        if (p.speed < min_speed) {
          p.separation_margin_required = 0.16;
          p.separation_margin = (min_speed - p.speed) / p.speed;
        } else if (p.speed > max_speed) {
          p.separation_margin_required = 0.26;
          p.separation_margin = (p.speed - max_speed) / max_speed;
        } else {
          p.separation_margin_required = 0.0;
          p.separation_margin = 0.0;
          p.meets = false;
        }
        if (p.separation_margin < p.separation_margin_required) p.meets = false;
      }
    } else if (range && std::isfinite(af)) {
      if (af < 2.5) {
        p.note = "AF below 2.5: critically damped, no separation margin required";
      } else {
        const double f = 17.0 * (1.0 - 1.0 / (af - 1.5));
        if (p.speed < min_speed) {
          p.separation_margin_required = std::min(16.0, f) / 100.0;
          p.separation_margin = (min_speed - p.speed) / p.speed;
        } else if (p.speed > max_speed) {
          p.separation_margin_required = std::min(26.0, 10.0 + f) / 100.0;
          p.separation_margin = (p.speed - max_speed) / max_speed;
        } else {
          p.separation_margin_required = 0.0;
          p.separation_margin = 0.0;
          p.note = "critical speed inside the operating range";
          p.meets = false;
        }
        if (p.meets && p.separation_margin < p.separation_margin_required) p.meets = false;
      }
    }
    out.push_back(p);
  }
  return out;
}

std::vector<Api617Peak> Api617Assessment(const HarmonicResponseResult& r,
                                         const HarmonicResponseOptions& options) {
  std::vector<Api617Peak> out;
  for (const auto& u : r.unbalance)
    if (!u.valid) return out;
  std::vector<std::string> locations;
  for (const auto& u : r.unbalance)
    if (std::find(locations.begin(), locations.end(), u.location) == locations.end())
      locations.push_back(u.location);
  for (const auto& loc : locations) {
    std::vector<double> w, a;
    for (const auto& u : r.unbalance)
      if (u.location == loc) {
        w.push_back(u.speed);
        a.push_back(u.amplitude);
      }
    for (auto& p : Api617Peaks(loc, w, a, options.min_operating_speed, options.max_operating_speed))
      out.push_back(std::move(p));
  }
  return out;
}

std::string DisplacementZone(double ratio, const std::array<double, 3>& z) {
  if (ratio < z[0]) return "A";
  if (ratio < z[1]) return "B";
  if (ratio < z[2]) return "C";
  return "D";
}

std::vector<DisturbanceLine> DisturbanceLines(const ClosedLoopDefinition& def,
                                              const std::vector<SignalInfo>& inputs,
                                              const std::vector<ImbalanceSpec>& imbalance,
                                              const std::vector<RunoutSpec>& runout) {
  std::vector<DisturbanceLine> out;
  for (const auto& im : imbalance) {
    const int ix = FindSignal(inputs, signal_name::Force(im.node, 0));
    const int iy = FindSignal(inputs, signal_name::Force(im.node, 1));
    if (ix < 0 || iy < 0)
      throw std::logic_error("disturbances: no force input at an imbalance node");
    out.push_back({ix, im.amount, im.phase, 1, true, -1});
    out.push_back({iy, im.amount, im.phase - 0.5 * 3.14159265358979323846, 1, true, -1});
  }
  for (size_t r = 0; r < runout.size(); ++r) {
    const BearingSpec& b = def.bearings.at(runout[r].bearing);
    const double th[2] = {b.frame_angle + b.sensor_x.angle, b.frame_angle + b.sensor_y.angle};
    for (const auto& h : runout[r].harmonics)
      for (int a = 0; a < 2; ++a)
        out.push_back({SignalIndex(inputs, signal_name::Runout(b.name, a)), h.amplitude,
                       h.phase - h.order * th[a], h.order, false, static_cast<int>(r)});
  }
  return out;
}

HarmonicResponseResult HarmonicResponse(const ClosedLoopDefinition& def,
                                        const std::vector<ImbalanceSpec>& imbalance,
                                        const std::vector<RunoutSpec>& runout,
                                        const HarmonicResponseOptions& opt) {
  HarmonicResponseResult res;
  const auto inputs = ClosedLoopInputs(def.bearings, def.force_nodes);
  const auto outputs = ClosedLoopOutputs(def.bearings, def.output_nodes);
  const int nu = static_cast<int>(inputs.size()), ny = static_cast<int>(outputs.size());
  const int nb = static_cast<int>(def.bearings.size());

  // Sources: name and, per harmonic, the input phasor vector (at unit speed
  // factor; imbalance scales with Omega^2).
  struct Source {
    std::string name;
    std::map<int, Eigen::VectorXcd> u;  // harmonic -> inputs
    bool imbalance = false;
  };
  std::vector<Source> sources;
  const std::vector<DisturbanceLine> lines = DisturbanceLines(def, inputs, imbalance, runout);
  if (!imbalance.empty()) {
    Source s;
    s.name = "imbalance";
    s.imbalance = true;
    Eigen::VectorXcd u = Eigen::VectorXcd::Zero(nu);
    for (const auto& l : lines)
      if (l.imbalance) u(l.input) += l.amplitude * std::polar(1.0, l.phase);
    s.u[1] = u;
    sources.push_back(s);
  }
  for (size_t r = 0; r < runout.size(); ++r) {
    Source s;
    s.name = "runout:" + def.bearings.at(runout[r].bearing).name;
    for (const auto& l : lines) {
      if (l.runout_table != static_cast<int>(r)) continue;
      if (!s.u.count(l.order)) s.u[l.order] = Eigen::VectorXcd::Zero(nu);
      s.u[l.order](l.input) = l.amplitude * std::polar(1.0, l.phase);
    }
    sources.push_back(s);
  }
  std::set<int> harmonics;
  for (const auto& s : sources)
    for (const auto& [h, u] : s.u) harmonics.insert(h);
  res.harmonics = static_cast<int>(harmonics.size());
  if (sources.empty()) return res;

  // Output indices per bearing axis.
  auto idx = [&](const std::string& n) {
    const int i = FindSignal(outputs, n);
    if (i < 0) throw std::logic_error("harmonic response: no output " + n);
    return i;
  };

  for (double w : opt.speeds) {
    const ClosedLoopBlocks blocks = AssembleClosedLoop(def, w, ControllerForm::kOpen);
    HarmonicSolver solver(def, blocks);
    std::map<int, Eigen::VectorXcd> total;  // harmonic -> combined outputs
    Eigen::VectorXcd imbalance_1x;          // the imbalance source alone at 1X
    for (int h : harmonics) {
      std::vector<int> which;
      Eigen::MatrixXcd U(nu, 0);
      for (size_t k = 0; k < sources.size(); ++k) {
        auto it = sources[k].u.find(h);
        if (it == sources[k].u.end()) continue;
        U.conservativeResize(nu, U.cols() + 1);
        U.col(U.cols() - 1) = it->second * (sources[k].imbalance ? w * w : 1.0);
        which.push_back(static_cast<int>(k));
      }
      const Eigen::MatrixXcd Y = solver.Solve(h * w, U);
      Eigen::VectorXcd sum = Eigen::VectorXcd::Zero(ny);
      for (size_t c = 0; c < which.size(); ++c) {
        sum += Y.col(c);
        if (h == 1 && sources[which[c]].imbalance) imbalance_1x = Y.col(c);
        for (int o = 0; o < ny; ++o)
          res.rows.push_back(
              {w, sources[which[c]].name, h, h * w / kTwoPi, outputs[o].name, Y(o, c)});
      }
      total[h] = sum;
    }
    // Combined per bearing axis and bearing.
    for (int bi = 0; bi < nb; ++bi) {
      const BearingSpec& b = def.bearings[bi];
      const Actuator act(b.actuator);
      double disp_peak_axis[2] = {0, 0};
      for (int a = 0; a < 2; ++a) {
        const int iv = idx(signal_name::Voltage(b.name, a)),
                  ii = idx(signal_name::Current(b.name, a)), id = idx(signal_name::Disp(b.name, a));
        double vpeak = 0, vsq = 0, ipeak = 0, dpeak = 0, vmax = -1;
        int worst = 0;
        for (const auto& [h, y] : total) {
          const double v = std::abs(y(iv));
          res.waterfall.push_back({w, b.name, kAxis[a], h, h * w / kTwoPi, v});
          vpeak += v;
          vsq += v * v;
          if (v > vmax) {
            vmax = v;
            worst = h;
          }
          ipeak += std::abs(y(ii));
          dpeak += std::abs(y(id));
        }
        disp_peak_axis[a] = dpeak;
        VoltageMarginRow vr{w,
                            b.name,
                            kAxis[a],
                            vpeak,
                            std::sqrt(0.5 * vsq),
                            b.amplifier.max_voltage,
                            std::numeric_limits<double>::quiet_NaN(),
                            worst};
        if (vr.limit > 0) vr.margin = 1.0 - vpeak / vr.limit;
        res.voltage.push_back(vr);
        double ilim = 0.0;
        for (double l : {b.actuator.max_current, b.amplifier.max_current})
          if (l > 0) ilim = ilim > 0 ? std::min(ilim, l) : l;
        CurrentMarginRow cr{w,
                            b.name,
                            kAxis[a],
                            b.actuator.bias_current + ipeak,
                            ilim,
                            std::numeric_limits<double>::quiet_NaN(),
                            act.Ki() * ipeak + act.Ks() * dpeak,
                            act.LoadCapacity()};
        if (ilim > 0) cr.current_margin = 1.0 - cr.peak_current / ilim;
        res.current.push_back(cr);
      }
      (void)disp_peak_axis;
      const double clearance = opt.clearance > 0 ? opt.clearance : b.catcher_clearance;
      auto orbit_row = [&](const std::string& location, int ox, int oy) {
        double peak = 0;
        for (const auto& [h, y] : total) peak += Major(y(ox), y(oy));
        DisplacementMarginRow dr{
            w, location, peak, clearance, std::numeric_limits<double>::quiet_NaN(), ""};
        if (clearance > 0) {
          dr.ratio = peak / clearance;
          dr.zone = DisplacementZone(dr.ratio, opt.zones);
        }
        res.displacement.push_back(dr);
      };
      orbit_row(b.name, idx(signal_name::Disp(b.name, 0)), idx(signal_name::Disp(b.name, 1)));
      orbit_row(b.name + ".rotor", idx(signal_name::Node(b.rotor_node, 0)),
                idx(signal_name::Node(b.rotor_node, 1)));
    }
    // Response nodes: absolute orbits against their own clearance.
    for (const ResponseNode& rn : opt.nodes) {
      const int ox = idx(signal_name::Node(rn.node, 0)), oy = idx(signal_name::Node(rn.node, 1));
      double peak = 0;
      for (const auto& [h, y] : total) peak += Major(y(ox), y(oy));
      DisplacementMarginRow dr{
          w, rn.name, peak, rn.clearance, std::numeric_limits<double>::quiet_NaN(), ""};
      if (rn.clearance > 0) {
        dr.ratio = peak / rn.clearance;
        dr.zone = DisplacementZone(dr.ratio, opt.zones);
      }
      res.displacement.push_back(dr);
    }
    // The imbalance response alone (API 617 peaks, analysis/harmonic_response.h).
    if (imbalance_1x.size() > 0) {
      const auto add = [&](const std::string& location, int ox, int oy) {
        res.unbalance.push_back({w, location, Major(imbalance_1x(ox), imbalance_1x(oy))});
      };
      for (const BearingSpec& b : def.bearings) {
        add(b.name, idx(signal_name::Disp(b.name, 0)), idx(signal_name::Disp(b.name, 1)));
        add(b.name + ".rotor", idx(signal_name::Node(b.rotor_node, 0)),
            idx(signal_name::Node(b.rotor_node, 1)));
      }
      for (const ResponseNode& rn : opt.nodes)
        add(rn.name, idx(signal_name::Node(rn.node, 0)), idx(signal_name::Node(rn.node, 1)));
    }
  }
  return res;
}

}  // namespace ambsynth
