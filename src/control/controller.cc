#include "ambsynth/control/controller.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "ambsynth/control/blocks.h"
#include "ambsynth/control/digital.h"

namespace ambsynth {

namespace {

using Complex = std::complex<double>;

// Re-throws a block's "field: why" error with the block's place in the chain appended, so the
// message still starts with the field name.
template <typename F>
auto WithContext(const std::string& where, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{} ({})", e.what(), where));
  }
}

std::string LeadName(size_t i) { return fmt::format("lead {}", i + 1); }

std::string NotchName(const NotchSpec& n, size_t i) {
  return n.name.empty() ? fmt::format("notch {}", i + 1) : fmt::format("notch '{}'", n.name);
}

[[noreturn]] void Bad(const char* field, const std::string& why) {
  throw std::invalid_argument(fmt::format("{}: {}", field, why));
}

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

std::string FormatHz(double hz) {
  if (std::abs(hz) >= 1e3) return fmt::format("{:.3g} kHz", hz / 1e3);
  return fmt::format("{:.3g} Hz", hz);
}

void CheckAntiAlias(const DigitalSpec& d) {
  if (d.anti_alias_order != 1 && d.anti_alias_order != 2)
    Bad("anti_alias_order", fmt::format("must be 1 or 2 (got {})", d.anti_alias_order));
  if (d.anti_alias_hz != 0 && (!(d.anti_alias_hz > 0) || !std::isfinite(d.anti_alias_hz)))
    Bad("anti_alias_hz", fmt::format("the anti-alias corner must be positive and finite (or 0 "
                                     "for none; got {} Hz)",
                                     d.anti_alias_hz));
}

void CheckDigital(const ControllerSpec& spec) {
  const DigitalSpec& d = spec.digital;
  if (!(d.sample_rate_hz >= 0) || !std::isfinite(d.sample_rate_hz))
    Bad("sample_rate",
        fmt::format("must be >= 0 and finite (0: analog; got {} Hz)", d.sample_rate_hz));
  if (!d.enabled()) return;
  if (!(d.computation_delay >= 0) || !std::isfinite(d.computation_delay))
    Bad("computation_delay", fmt::format("must be >= 0 (got {:g} s)", d.computation_delay));
  CheckAntiAlias(d);
  if (spec.delay != 0)
    Bad("delay",
        "a Pade delay block is not allowed in a digital controller (the digital "
        "chain's delay is digital.computation_delay)");
  // Tracking notches are left to NyquistWarnings: they cross Nyquist only at some speeds.
  std::optional<ControllerCorner> top;
  for (const ControllerCorner& c : ControllerCorners(spec, std::nullopt))
    if (!top || c.w > top->w) top = c;
  if (top && d.sample_rate_hz < 2.0 * top->w / kTwoPi)
    Bad("sample_rate",
        fmt::format("{} is below twice the highest controller corner ({} at {}); the Nyquist "
                    "frequency (half the sample rate) must not lie below a fixed corner: use at "
                    "least {}",
                    FormatHz(d.sample_rate_hz), top->block, FormatHz(top->w / kTwoPi),
                    FormatHz(2.0 * top->w / kTwoPi)));
}

StateSpace Negated(StateSpace g) {
  g.C = -g.C;
  g.D = -g.D;
  return g;
}

}  // namespace

bool NotchSpec::OnAt(double omega, double min_tracking_frequency) const {
  const bool in_range = omega >= on_from && (on_to <= 0 || omega < on_to);
  if (!in_range) return false;
  return !tracking || harmonic * omega >= min_tracking_frequency;
}

void CheckController(const ControllerSpec& spec) {
  if (spec.kp == 0 && spec.kd == 0 && spec.kint == 0)
    Bad("kp", "the controller has no P, I or D term");
  // The P, I and D blocks; each time constant only matters when its term is present. The
  // field names are the spec's (tau_p, tau_d), which start with the blocks' "tau".
  if (spec.kp != 0) {
    if (!std::isfinite(spec.kp)) Bad("kp", fmt::format("must be finite (got {})", spec.kp));
    if (!(spec.tau_p >= 0) || !std::isfinite(spec.tau_p))
      Bad("tau_p", fmt::format("the proportional time constant must be >= 0 (got {})", spec.tau_p));
  }
  if (spec.kd != 0) {
    if (!std::isfinite(spec.kd)) Bad("kd", fmt::format("must be finite (got {})", spec.kd));
    if (!(spec.tau_d > 0) || !std::isfinite(spec.tau_d))
      Bad("tau_d",
          fmt::format("the derivative time constant must be positive (got {})", spec.tau_d));
  }
  if (spec.kint != 0) IntegratorBlock(spec.kint, spec.tau_int);
  for (size_t i = 0; i < spec.leads.size(); ++i) {
    const LeadSpec& l = spec.leads[i];
    WithContext(LeadName(i), [&] {
      if (l.centre > 0) {
        LeadFromCentre(l.centre, l.gain);
      } else if (l.centre < 0 || std::isnan(l.centre)) {
        Bad("centre",
            fmt::format("must be positive (or 0 for a zero/pole/gain lead; got {})", l.centre));
      } else {
        LeadBlock(l.kld, l.z0, l.p0);
      }
    });
  }
  for (size_t i = 0; i < spec.notches.size(); ++i) {
    const NotchSpec& n = spec.notches[i];
    WithContext(NotchName(n, i), [&] {
      if (n.tracking) {
        if (!(n.harmonic > 0) || !std::isfinite(n.harmonic))
          Bad("harmonic",
              fmt::format("a tracking notch's harmonic must be positive (got {})", n.harmonic));
        if (!(n.q > 0) || !std::isfinite(n.q))
          Bad("q", fmt::format("the notch quality factor must be positive (got {})", n.q));
      } else {
        if (!(n.centre > 0) || !std::isfinite(n.centre))
          Bad("centre",
              fmt::format("a fixed notch's centre frequency must be positive (got {})", n.centre));
        NotchBlock(n.centre, n.q);
      }
      if (std::isnan(n.on_from)) Bad("on_from", "must be a number");
      if (std::isnan(n.on_to)) Bad("on_to", "must be a number");
      if (n.on_to > 0 && !(n.on_to > n.on_from))
        Bad("on_to", fmt::format("the switch-off speed ({} rad/s) must exceed the switch-on "
                                 "speed ({} rad/s); use 0 for no upper limit",
                                 n.on_to, n.on_from));
    });
  }
  if (spec.lowpass != 0) {
    if (!(spec.lowpass > 0))
      Bad("lowpass", fmt::format("must be positive (or 0 for none; got {})", spec.lowpass));
    LowPassBlock(spec.lowpass, spec.lowpass_order);
  }
  if (spec.delay != 0) PadeDelay(spec.delay, spec.delay_order);
  CheckDigital(spec);
}

StateSpace AntiAliasFilter(const DigitalSpec& d) {
  if (!d.enabled() || d.anti_alias_hz == 0) return StaticGain(1.0);
  CheckAntiAlias(d);
  return LowPassBlock(kTwoPi * d.anti_alias_hz, d.anti_alias_order);
}

std::vector<ControllerBlock> ControllerChain(const ControllerSpec& spec, double omega) {
  CheckController(spec);
  // Parallel P + I + D, acting on e = -y.
  std::optional<StateSpace> pid;
  const auto add = [&pid](const StateSpace& g) { pid = pid ? Parallel(*pid, g) : g; };
  if (spec.kp != 0) add(ProportionalBlock(spec.kp, spec.tau_p));
  if (spec.kint != 0) add(IntegratorBlock(spec.kint, spec.tau_int));
  if (spec.kd != 0) add(DerivativeBlock(spec.kd, spec.tau_d));
  std::vector<ControllerBlock> chain;
  chain.push_back({"pid", Negated(*pid)});  // CheckController: at least one term
  for (size_t i = 0; i < spec.leads.size(); ++i) {
    const LeadSpec& l = spec.leads[i];
    chain.push_back({fmt::format("lead.{}", i), l.centre > 0 ? LeadFromCentre(l.centre, l.gain)
                                                             : LeadBlock(l.kld, l.z0, l.p0)});
  }
  for (size_t i = 0; i < spec.notches.size(); ++i) {
    const NotchSpec& n = spec.notches[i];
    if (!n.OnAt(omega, spec.min_tracking_frequency)) continue;
    chain.push_back({fmt::format("notch.{}", i), WithContext(NotchName(n, i), [&] {
                       return NotchBlock(n.CentreAt(omega), n.q);
                     })});
  }
  if (spec.lowpass > 0)
    chain.push_back({"lowpass", LowPassBlock(spec.lowpass, spec.lowpass_order)});
  if (spec.delay > 0) chain.push_back({"delay", PadeDelay(spec.delay, spec.delay_order)});
  return chain;
}

StateSpace RealizeController(const ControllerSpec& spec, double omega) {
  const std::vector<ControllerBlock> chain = ControllerChain(spec, omega);
  StateSpace g = chain.front().system;
  for (size_t k = 1; k < chain.size(); ++k) g = Series(g, chain[k].system);
  return g;
}

Eigen::VectorXd CarryChainStates(const std::vector<ControllerBlock>& from,
                                 const std::vector<ControllerBlock>& to, const Eigen::VectorXd& x,
                                 double e, bool discrete) {
  std::map<std::string, Eigen::VectorXd> kept;  // the old states by block
  Eigen::Index at = 0;
  for (const ControllerBlock& b : from) {
    const Eigen::Index k = b.system.states();
    if (at + k <= x.size()) kept[b.label] = x.segment(at, k);
    at += k;
  }
  if (at != x.size())
    throw std::invalid_argument(
        fmt::format("the controller has {} states before the switch, got {}", at, x.size()));
  Eigen::Index states = 0;
  for (const ControllerBlock& b : to) states += b.system.states();
  Eigen::VectorXd out(states);
  at = 0;
  double v = e;  // the signal entering the block
  for (const ControllerBlock& b : to) {
    const StateSpace& g = b.system;
    const Eigen::Index k = g.states();
    Eigen::VectorXd xb = Eigen::VectorXd::Zero(k);
    if (auto it = kept.find(b.label); it != kept.end() && it->second.size() == k) {
      xb = it->second;
    } else if (k > 0) {
      // Switched on: its equilibrium for the constant input v, (E - A) x = B v
      // with E = 0 (continuous, x' = 0) or I (discrete, x[k+1] = x[k]).
      Eigen::MatrixXd m = -g.A;
      if (discrete) m.diagonal().array() += 1.0;
      const Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
      if (lu.isInvertible()) xb = lu.solve(g.B.col(0) * v);
    }
    if (k > 0) out.segment(at, k) = xb;
    v = (k > 0 ? g.C.row(0).dot(xb) : 0.0) + g.D(0, 0) * v;
    at += k;
  }
  return out;
}

Eigen::VectorXd TransferControllerStates(const ControllerSpec& spec, double omega_from,
                                         double omega_to, const Eigen::VectorXd& x, double e) {
  return CarryChainStates(ControllerChain(spec, omega_from), ControllerChain(spec, omega_to), x, e,
                          false);
}

Complex ControllerTf(const ControllerSpec& spec, double omega, Complex s) {
  CheckController(spec);
  Complex pid = 0.0;
  if (spec.kp != 0) pid += ProportionalTf(spec.kp, spec.tau_p, s);
  if (spec.kint != 0) pid += IntegratorTf(spec.kint, spec.tau_int, s);
  if (spec.kd != 0) pid += DerivativeTf(spec.kd, spec.tau_d, s);
  Complex g = -pid;
  for (const LeadSpec& l : spec.leads) {
    if (l.centre > 0) {
      const double r = std::sqrt(l.gain);
      g *= LeadTf(l.gain, -l.centre / r, -l.centre * r, s);
    } else {
      g *= LeadTf(l.kld, l.z0, l.p0, s);
    }
  }
  for (size_t i = 0; i < spec.notches.size(); ++i) {
    const NotchSpec& n = spec.notches[i];
    if (!n.OnAt(omega, spec.min_tracking_frequency)) continue;
    g *= WithContext(NotchName(n, i), [&] { return NotchTf(n.CentreAt(omega), n.q, s); });
  }
  if (spec.lowpass > 0) g *= LowPassTf(spec.lowpass, spec.lowpass_order, s);
  if (spec.delay > 0) g *= PadeTf(spec.delay, spec.delay_order, s);
  return g;
}

}  // namespace ambsynth
