// Harmonic (disturbance) response on the analytic rigid-mass rig of
// testutil/amb_rig.h: one node of mass m on one bearing (two
// identical axes), coil current loop with back-EMF, first-order sensor, P + D
// chain. Closed forms per axis (written out by hand):
//   X = F / (m s^2 - Ks - Ki [Kpa ga C Hs / (L s + Kpa) - Kb L s^2 / ((L s + R)(L s + Kpa))])
//   I = Kpa ga C Hs X / (L s + Kpa) - Kb L s^2 X / ((L s + R)(L s + Kpa))
//   V = R I + L s I + Kb s X       (control-coil voltage)
// with C = -(P + D) (u / y), Hs = Gs ws / (s + ws), s = j Omega, and the
// imbalance force F_x = U Omega^2 e^{j phase}, F_y = -j F_x (forward).
// Runout r enters the sensor: Y_sensor = Hs (X + r), so X = Ki Kpa ga C Hs r / ((L s + Kpa) D(s)).
#include "ambsynth/analysis/harmonic_response.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "ambsynth/control/blocks.h"
#include "ambsynth/system/closed_loop.h"
#include "testutil/amb_rig.h"

namespace ambsynth {
namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

using ::ambsynth::testing::Rig;

// The shared rig (testutil/amb_rig.h) with an amplifier limit and a catcher
// clearance for the margins.
Rig MakeRig() {
  Rig r = ::ambsynth::testing::MakeRig();
  r.def.bearings[0].amplifier.max_voltage = 60.0;
  r.def.bearings[0].catcher_clearance = 0.25e-3;
  return r;
}

struct Closed {
  cd X, I, V;
};

// Response to a force phasor F (imbalance) or a runout phasor r at s = j w.
Closed ClosedForm(const Rig& r, double w, cd F, cd runout) {
  const cd s(0.0, w);
  const cd Hs = r.Gs * r.ws / (s + r.ws);
  const cd C =
      -(ProportionalTf(r.ctrl.kp, r.ctrl.tau_p, s) + DerivativeTf(r.ctrl.kd, r.ctrl.tau_d, s));
  const cd a = r.Kpa * r.ga * C * Hs / (r.L * s + r.Kpa);  // I per (X + r)
  const cd b =
      r.Kb * r.L * s * s / ((r.L * s + r.R) * (r.L * s + r.Kpa));  // back-EMF current per X
  const cd D = r.m * s * s - r.Ks - r.Ki * (a - b);
  Closed c;
  c.X = (F + r.Ki * a * runout) / D;
  c.I = a * (c.X + runout) - b * c.X;
  c.V = r.R * c.I + r.L * s * c.I + r.Kb * s * c.X;
  return c;
}

cd Find(const HarmonicResponseResult& res, double w, const std::string& source, int h,
        const std::string& out) {
  for (const auto& row : res.rows)
    if (row.speed == w && row.source == source && row.harmonic == h && row.output == out)
      return row.value;
  ADD_FAILURE() << "no row " << source << " " << h << " " << out;
  return 0.0;
}

double Rel(cd a, cd b) { return std::abs(a - b) / std::abs(b); }

TEST(HarmonicResponse, ImbalanceMatchesClosedForm) {
  const Rig r = MakeRig();
  const double U = 2e-5, phase = 0.3;
  HarmonicResponseOptions o;
  for (double rpm : {600.0, 3000.0, 9000.0, 24000.0, 60000.0})
    o.speeds.push_back(rpm * 2 * kPi / 60);
  const auto res = HarmonicResponse(r.def, {{0, U, phase}}, {}, o);
  for (double w : o.speeds) {
    const cd Fx = U * w * w * std::polar(1.0, phase), Fy = -cd(0, 1) * Fx;
    const Closed cx = ClosedForm(r, w, Fx, 0.0), cy = ClosedForm(r, w, Fy, 0.0);
    EXPECT_LT(Rel(Find(res, w, "imbalance", 1, "disp.brg.x"), cx.X), 1e-8) << w;
    EXPECT_LT(Rel(Find(res, w, "imbalance", 1, "node1.y"), cy.X), 1e-8) << w;
    EXPECT_LT(Rel(Find(res, w, "imbalance", 1, "current.brg.x"), cx.I), 1e-8) << w;
    EXPECT_LT(Rel(Find(res, w, "imbalance", 1, "voltage.brg.x"), cx.V), 1e-8) << w;
    EXPECT_LT(Rel(Find(res, w, "imbalance", 1, "voltage.brg.y"), cy.V), 1e-8) << w;
  }
  // Margins: one harmonic, so peak = |V|, RMS = |V| / sqrt 2; orbit circular
  // (forward), major semi-axis |X|.
  const double w = o.speeds[2];
  const Closed cx = ClosedForm(r, w, U * w * w * std::polar(1.0, phase), 0.0);
  for (const auto& v : res.voltage)
    if (v.speed == w) {
      EXPECT_NEAR(v.peak, std::abs(cx.V), 1e-8 * std::abs(cx.V));
      EXPECT_NEAR(v.rms, std::abs(cx.V) / std::sqrt(2.0), 1e-8 * std::abs(cx.V));
      EXPECT_NEAR(v.margin, 1.0 - std::abs(cx.V) / 60.0, 1e-8);
    }
  for (const auto& d : res.displacement)
    if (d.speed == w && d.location == "brg") {
      EXPECT_NEAR(d.peak, std::abs(cx.X), 1e-8 * std::abs(cx.X));
      EXPECT_NEAR(d.ratio, std::abs(cx.X) / 0.25e-3, 1e-8);
      EXPECT_EQ(d.zone, DisplacementZone(d.ratio, o.zones));
    }
}

TEST(HarmonicResponse, RunoutMatchesClosedFormAndSensorAngleConvention) {
  const Rig r = MakeRig();
  RunoutSpec ro{0, {{1, 1e-6, 0.2}, {2, 0.5e-6, -1.0}, {5, 0.3e-6, 2.0}}};
  HarmonicResponseOptions o;
  o.speeds = {2 * kPi * 50.0, 2 * kPi * 200.0};
  const auto res = HarmonicResponse(r.def, {}, {ro}, o);
  for (double w : o.speeds)
    for (const auto& h : ro.harmonics) {
      // x sensor at 0 deg sees amplitude e^{j phase}; y sensor at 90 deg sees it
      // delayed by h * 90 deg (disturbance_config.h).
      const cd rx = h.amplitude * std::polar(1.0, h.phase);
      const cd ry = h.amplitude * std::polar(1.0, h.phase - h.order * 0.5 * kPi);
      const Closed cx = ClosedForm(r, h.order * w, 0.0, rx),
                   cy = ClosedForm(r, h.order * w, 0.0, ry);
      EXPECT_LT(Rel(Find(res, w, "runout:brg", h.order, "disp.brg.x"), cx.X), 1e-8);
      EXPECT_LT(Rel(Find(res, w, "runout:brg", h.order, "disp.brg.y"), cy.X), 1e-8);
      EXPECT_LT(Rel(Find(res, w, "runout:brg", h.order, "voltage.brg.x"), cx.V), 1e-8);
      // Isotropic rig: y = x delayed by h * 90 deg exactly.
      const cd ratio = Find(res, w, "runout:brg", h.order, "disp.brg.y") /
                       Find(res, w, "runout:brg", h.order, "disp.brg.x");
      EXPECT_LT(std::abs(ratio - std::polar(1.0, -h.order * 0.5 * kPi)), 1e-12);
    }
  EXPECT_EQ(res.harmonics, 3);
  EXPECT_EQ(res.waterfall.size(), 2u * 2u * 3u);  // speeds x axes x harmonics
}

TEST(HarmonicResponse, SuperpositionScalingAndPhase) {
  const Rig r = MakeRig();
  HarmonicResponseOptions o;
  o.speeds = {2 * kPi * 80.0};
  const double w = o.speeds[0];
  const auto a = HarmonicResponse(r.def, {{0, 1e-5, 0.0}}, {}, o);
  const auto b = HarmonicResponse(r.def, {{0, 2e-5, 0.0}}, {}, o);
  const auto c = HarmonicResponse(r.def, {{0, 1e-5, 0.7}}, {}, o);
  const RunoutSpec ro{0, {{1, 1e-6, 0.4}}};
  const auto d = HarmonicResponse(r.def, {}, {ro}, o);
  const auto e = HarmonicResponse(r.def, {{0, 1e-5, 0.0}}, {ro}, o);
  for (const char* out : {"disp.brg.x", "current.brg.y", "voltage.brg.x"}) {
    const cd ya = Find(a, w, "imbalance", 1, out);
    // Doubling the imbalance doubles the response.
    EXPECT_LT(std::abs(Find(b, w, "imbalance", 1, out) - 2.0 * ya), 1e-12 * std::abs(ya));
    // Rotating its phase rotates the response phase.
    EXPECT_LT(std::abs(Find(c, w, "imbalance", 1, out) - ya * std::polar(1.0, 0.7)),
              1e-12 * std::abs(ya));
  }
  // Imbalance and runout add: the combined 1X voltage of e is |V_imb + V_runout|.
  const cd vi = Find(a, w, "imbalance", 1, "voltage.brg.x"),
           vr = Find(d, w, "runout:brg", 1, "voltage.brg.x");
  double combined = -1;
  for (const auto& row : e.waterfall)
    if (row.axis == "x" && row.harmonic == 1) combined = row.voltage;
  EXPECT_NEAR(combined, std::abs(vi + vr), 1e-10 * std::abs(vi + vr));
}

TEST(HarmonicResponse, DisplacementZones) {
  const std::array<double, 3> z{0.3, 0.4, 0.5};
  EXPECT_EQ(DisplacementZone(0.29, z), "A");
  EXPECT_EQ(DisplacementZone(0.3, z), "B");
  EXPECT_EQ(DisplacementZone(0.45, z), "C");
  EXPECT_EQ(DisplacementZone(0.5, z), "D");
}

// API 617 on a single mode, checked by hand. The imbalance response of one
// mode, a(r) = r^2 / sqrt((1 - r^2)^2 + (2 zeta r)^2) with r = Omega / wn,
// peaks at r_p = 1 / sqrt(1 - 2 zeta^2); its half-power points solve
// a(r) = a(r_p) / sqrt(2) (found here by bisection on the closed form), and
// AF = r_p / (r2 - r1), close to 1 / (2 zeta) for light damping.
TEST(Api617, AmplificationFactorAndSeparationMarginOfASingleMode) {
  const double wn = 100.0;
  const auto curve = [](double r, double zeta) {
    return r * r / std::sqrt((1 - r * r) * (1 - r * r) + (2 * zeta * r) * (2 * zeta * r));
  };
  const auto exact_af = [&](double zeta, double* rp_out) {
    const double rp = 1.0 / std::sqrt(1.0 - 2.0 * zeta * zeta);
    const double half = curve(rp, zeta) / std::sqrt(2.0);
    const auto solve = [&](double lo, double hi) {  // curve - half changes sign in [lo, hi]
      const double slo = curve(lo, zeta) - half;
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        ((curve(mid, zeta) - half) * slo > 0 ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    };
    *rp_out = rp;
    return rp / (solve(rp, 3.0) - solve(0.2, rp));
  };
  std::vector<double> w, a;
  const double zeta = 0.05;
  for (int i = 0; i <= 4000; ++i) {
    const double r = 0.2 + 2.8 * i / 4000.0;
    w.push_back(r * wn);
    a.push_back(curve(r, zeta));
  }
  double rp = 0.0;
  const double af = exact_af(zeta, &rp);
  EXPECT_NEAR(af, 1.0 / (2.0 * zeta), 0.02 * af);  // light damping: 10
  // Peak below the operating range 1.5-2 wn: SM required
  // min(16, 17 (1 - 1 / (AF - 1.5))) % = 15.0 %, actual (1.5 - r_p) / r_p = 49.6 %.
  auto p = Api617Peaks("x", w, a, 1.5 * wn, 2.0 * wn);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NEAR(p[0].speed, rp * wn, 1e-4 * wn);
  EXPECT_NEAR(p[0].amplification_factor, af, 1e-3 * af);
  const double f = 17.0 * (1.0 - 1.0 / (p[0].amplification_factor - 1.5));
  EXPECT_NEAR(p[0].separation_margin_required, f / 100.0, 1e-12);
  EXPECT_NEAR(p[0].separation_margin_required, 0.150, 0.002);
  EXPECT_NEAR(p[0].separation_margin, (1.5 - rp) / rp, 1e-4);
  EXPECT_TRUE(p[0].meets);
  // Peak above the operating range 0.5-0.9 wn: 10 + 15.0 = 25.0 % required,
  // (r_p - 0.9) / 0.9 = 11.4 % there: fails.
  p = Api617Peaks("x", w, a, 0.5 * wn, 0.9 * wn);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NEAR(p[0].separation_margin_required, (10.0 + f) / 100.0, 1e-12);
  EXPECT_NEAR(p[0].separation_margin, (rp - 0.9) / 0.9, 1e-4);
  EXPECT_FALSE(p[0].meets);
  // Inside the range: fails, with its reason.
  p = Api617Peaks("x", w, a, 0.9 * wn, 1.2 * wn);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FALSE(p[0].meets);
  EXPECT_EQ(p[0].note, "critical speed inside the operating range");
  // Heavily damped (zeta 0.3): AF = 1.67 (closed form) < 2.5, no SM required.
  std::vector<double> a3;
  for (double x : w) a3.push_back(curve(x / wn, 0.3));
  p = Api617Peaks("x", w, a3, 0.9 * wn, 1.2 * wn);
  ASSERT_EQ(p.size(), 1u);
  double rp3 = 0.0;
  EXPECT_NEAR(p[0].amplification_factor, exact_af(0.3, &rp3), 1e-3);
  EXPECT_LT(p[0].amplification_factor, 2.5);
  EXPECT_TRUE(p[0].meets);
  EXPECT_TRUE(std::isnan(p[0].separation_margin_required));
  // A grid that stops before the upper half-power point: no AF, so the peak
  // is judged against the largest margin any AF requires (16 % below the
  // range): met 50 % below a range from 1.5 wn, not met 9 % below one from
  // 1.1 wn. (r up to 1.012: past the peak at 1.0025, short of r2 = 1.05)
  std::vector<double> w4(w.begin(), w.begin() + 1160), a4(a.begin(), a.begin() + 1160);
  p = Api617Peaks("x", w4, a4, 1.5 * wn, 2.0 * wn);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(std::isnan(p[0].amplification_factor));
  EXPECT_EQ(p[0].separation_margin_required, 0.16);
  EXPECT_NEAR(p[0].separation_margin, 1.5 / 1.0025 - 1.0, 1e-3);
  EXPECT_TRUE(p[0].meets);
  p = Api617Peaks("x", w4, a4, 1.1 * wn, 2.0 * wn);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FALSE(p[0].meets);
}

// A peak on the flank of a larger one (two modes of equal strength, 1.0 wn
// with zeta 0.05 and 1.2 wn with zeta 0.01; the valley between them is at
// 0.82 of the first peak): the first's
// response rises again towards the second before falling to 0.707 of its
// own peak. The half-power search stops at the valley between them, so the
// first has no upper half-power point (AF undetermined, not a band that
// runs into the second peak's), and the second's band is its own: AF near
// 1 / (2 zeta) = 50 (measured 47.5: the first mode's response under it tilts
// the band; a band running into the first peak would give about 6).
TEST(Api617, HalfPowerSearchStopsAtTheValleyBetweenPeaks) {
  const double wn = 100.0;
  const auto mode = [](double r, double z) {
    return r * r / std::sqrt((1 - r * r) * (1 - r * r) + (2 * z * r) * (2 * z * r));
  };
  std::vector<double> w, a;
  for (int k = 0; k <= 4000; ++k) {
    const double r = 0.5 + k * 1.2 / 4000.0;
    w.push_back(r * wn);
    a.push_back(mode(r, 0.05) + mode(r / 1.2, 0.01));
  }
  const std::vector<Api617Peak> p = Api617Peaks("x", w, a, 2.0 * wn, 3.0 * wn);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0].speed / wn, 1.0, 0.02);
  EXPECT_TRUE(std::isnan(p[0].amplification_factor)) << p[0].amplification_factor;
  EXPECT_EQ(p[0].separation_margin_required, 0.16);
  EXPECT_TRUE(p[0].meets);
  EXPECT_NEAR(p[1].speed / wn, 1.2, 0.01);
  EXPECT_NEAR(p[1].amplification_factor, 50.0, 5.0);
}

// A sharp peak on a coarse grid. zeta = 0.02: AF = 1 / (2 zeta) = 25 (closed
// form), its half-power band 0.04 wn wide. Sampled every 0.1 wn, the grid
// flattens it: the AF computed from it is far lower (here below 2.5, which
// would call the mode critically damped) and no grid speed lies inside the
// band. The peak is flagged under-resolved, never exempted as critically
// damped, and its margin is met only against the largest requirement of any
// AF: 16 % below the range.
TEST(Api617, AnUnderResolvedPeakIsFlaggedAndJudgedAgainstTheWorstCase) {
  const double wn = 100.0, zeta = 0.02;
  std::vector<double> w, a;
  for (int i = 0; i <= 28; ++i) {
    const double r = 0.2 + 0.1 * i + 0.003;  // the grid misses the peak at r = 1.0004
    w.push_back(r * wn);
    a.push_back(r * r / std::sqrt((1 - r * r) * (1 - r * r) + (2 * zeta * r) * (2 * zeta * r)));
  }
  // Operating range from 1.12 wn: a margin of 12 %, below the 16 % that the
  // true AF of 25 needs (17 (1 - 1/23.5) = 16.3 %, capped at 16 %): fails.
  auto p = Api617Peaks("x", w, a, 1.12 * wn, 2.0 * wn);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FALSE(p[0].resolved);
  EXPECT_LT(p[0].band_speeds, kApi617MinBandSpeeds);
  EXPECT_LT(p[0].amplification_factor, 0.5 / zeta);  // a lower bound of the true 25
  EXPECT_NE(p[0].note.find("under-resolved"), std::string::npos) << p[0].note;
  EXPECT_NEAR(p[0].separation_margin_required, 0.16, 1e-12);
  EXPECT_FALSE(p[0].meets);
  // From 1.3 wn the margin (about 30 %) exceeds any requirement: met.
  p = Api617Peaks("x", w, a, 1.3 * wn, 2.0 * wn);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FALSE(p[0].resolved);
  EXPECT_TRUE(p[0].meets);
  // The same peak on a fine grid (0.002 wn): resolved, AF 25 to 2 %.
  std::vector<double> wf, af;
  for (int i = 0; i <= 1400; ++i) {
    const double r = 0.2 + 0.002 * i;
    wf.push_back(r * wn);
    af.push_back(r * r / std::sqrt((1 - r * r) * (1 - r * r) + (2 * zeta * r) * (2 * zeta * r)));
  }
  p = Api617Peaks("x", wf, af, 1.3 * wn, 2.0 * wn);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(p[0].resolved);
  EXPECT_NEAR(p[0].amplification_factor, 0.5 / zeta, 0.02 * 0.5 / zeta);
}

}  // namespace
}  // namespace ambsynth
