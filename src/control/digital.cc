#include "ambsynth/control/digital.h"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ambsynth/control/blocks.h"

namespace ambsynth {

namespace {

using Complex = std::complex<double>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

[[noreturn]] void Bad(const char* field, const std::string& why) {
  throw std::invalid_argument(fmt::format("{}: {}", field, why));
}

StateSpace AsContinuous(const DiscreteStateSpace& g) { return StateSpace{g.A, g.B, g.C, g.D}; }

// The interconnection algebra does not depend on whether the state equation is x' or x[k+1].
DiscreteStateSpace WithPeriod(StateSpace g, double T) {
  return DiscreteStateSpace{std::move(g.A), std::move(g.B), std::move(g.C), std::move(g.D), T};
}

void CheckSamePeriod(const DiscreteStateSpace& a, const DiscreteStateSpace& b, const char* what) {
  if (a.T != b.T)
    Bad("T", fmt::format("{}: the systems have different sample periods ({} s and {} s)", what, a.T,
                         b.T));
}

std::string FormatHz(double hz) {
  if (std::abs(hz) >= 1e3) return fmt::format("{:.3g} kHz", hz / 1e3);
  return fmt::format("{:.3g} Hz", hz);
}

std::string NotchName(const NotchSpec& n, size_t i) {
  return n.name.empty() ? fmt::format("notch {}", i + 1) : fmt::format("notch '{}'", n.name);
}

// One block of the chain, in RealizeController's order.
struct Block {
  std::string name;
  bool pid = false;     // summed into P + I + D (else in series)
  double w_char = 0.0;  // prewarping frequency, rad/s; 0: none (static)
  std::function<StateSpace()> realize;
  std::function<Complex(Complex)> tf;
};

std::vector<Block> Chain(const ControllerSpec& spec, double omega) {
  std::vector<Block> out;
  if (spec.kp != 0) {
    const double kp = spec.kp, tau = spec.tau_p;
    out.push_back({"P", true, tau > 0 ? 1.0 / tau : 0.0, [=] { return ProportionalBlock(kp, tau); },
                   [=](Complex s) { return ProportionalTf(kp, tau, s); }});
  }
  if (spec.kint != 0) {
    const double ki = spec.kint, tau = spec.tau_int;
    out.push_back({"I", true, tau > 0 ? 1.0 / tau : 0.0, [=] { return IntegratorBlock(ki, tau); },
                   [=](Complex s) { return IntegratorTf(ki, tau, s); }});
  }
  if (spec.kd != 0) {
    const double kd = spec.kd, tau = spec.tau_d;
    out.push_back({"D", true, tau > 0 ? 1.0 / tau : 0.0, [=] { return DerivativeBlock(kd, tau); },
                   [=](Complex s) { return DerivativeTf(kd, tau, s); }});
  }
  for (size_t i = 0; i < spec.leads.size(); ++i) {
    const LeadSpec& l = spec.leads[i];
    double kld = l.kld, z0 = l.z0, p0 = l.p0;
    if (l.centre > 0) {
      const double r = std::sqrt(l.gain);
      kld = l.gain;
      z0 = -l.centre / r;
      p0 = -l.centre * r;
    }
    out.push_back({fmt::format("lead {}", i + 1), false, std::sqrt(z0 * p0),
                   [=] { return LeadBlock(kld, z0, p0); },
                   [=](Complex s) { return LeadTf(kld, z0, p0, s); }});
  }
  for (size_t i = 0; i < spec.notches.size(); ++i) {
    const NotchSpec& n = spec.notches[i];
    if (!n.OnAt(omega, spec.min_tracking_frequency)) continue;
    const double w0 = n.CentreAt(omega), q = n.q;
    out.push_back({NotchName(n, i), false, w0, [=] { return NotchBlock(w0, q); },
                   [=](Complex s) { return NotchTf(w0, q, s); }});
  }
  if (spec.lowpass > 0) {
    const double w = spec.lowpass;
    const int order = spec.lowpass_order;
    out.push_back({"low-pass", false, w, [=] { return LowPassBlock(w, order); },
                   [=](Complex s) { return LowPassTf(w, order, s); }});
  }
  return out;
}

// The frequency a block is prewarped at, 0 when it is not (off, static, or too close to Nyquist).
double PrewarpAt(const DigitalSpec& d, double w_char) {
  const double limit = kPrewarpLimit * kPi / d.SamplePeriod();
  return d.prewarp && w_char > 0 && w_char < limit ? w_char : 0.0;
}

double TustinConstant(double T, double prewarp_w) {
  return prewarp_w > 0 ? prewarp_w / std::tan(0.5 * prewarp_w * T) : 2.0 / T;
}

void CheckDigitalChain(const ControllerSpec& spec) {
  CheckController(spec);
  if (!spec.digital.enabled())
    Bad("sample_rate",
        fmt::format("a digital chain needs a positive sample rate (got {} Hz: analog)",
                    spec.digital.sample_rate_hz));
}

}  // namespace

Eigen::MatrixXcd DiscreteStateSpace::Response(Complex z) const {
  return AsContinuous(*this).Response(z);
}

DiscreteStateSpace Series(const DiscreteStateSpace& first, const DiscreteStateSpace& second) {
  CheckSamePeriod(first, second, "series");
  return WithPeriod(Series(AsContinuous(first), AsContinuous(second)), first.T);
}

DiscreteStateSpace Parallel(const DiscreteStateSpace& a, const DiscreteStateSpace& b) {
  CheckSamePeriod(a, b, "parallel");
  return WithPeriod(Parallel(AsContinuous(a), AsContinuous(b)), a.T);
}

DiscreteStateSpace Tustin(const StateSpace& g, double T, double prewarp_w) {
  if (!(T > 0) || !std::isfinite(T))
    Bad("T", fmt::format("the sample period must be positive (got {} s)", T));
  if (!(prewarp_w >= 0) || !(prewarp_w < kPi / T))
    Bad("prewarp_w",
        fmt::format("the prewarping frequency must lie in [0, pi / T) = [0, {} rad/s) (got {})",
                    kPi / T, prewarp_w));
  const double c = TustinConstant(T, prewarp_w);
  const Eigen::Index n = g.A.rows();
  DiscreteStateSpace d;
  d.T = T;
  if (n == 0) {
    d.A = g.A;
    d.B = g.B;
    d.C = g.C;
    d.D = g.D;
    return d;
  }
  Eigen::MatrixXd m = -g.A;
  m.diagonal().array() += c;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(m);
  if (!(lu.rcond() > 1e-14))
    Bad("g", fmt::format("the system has a pole at s = {} (c I - A is singular)", c));
  const double r = std::sqrt(2.0 * c);
  Eigen::MatrixXd ap = g.A;
  ap.diagonal().array() += c;
  d.A = lu.solve(ap);
  const Eigen::MatrixXd mb = lu.solve(g.B);
  d.B = r * mb;
  // C (cI - A)^-1 = ((cI - A)^-T C^T)^T.
  d.C = r * m.transpose().partialPivLu().solve(g.C.transpose()).transpose();
  d.D = g.D + g.C * mb;
  return d;
}

namespace {

// The digital chain as its blocks in series order, each discretised (the
// matrices of Ad, Bd, Cd, Dd in a StateSpace): the P + I + D sum with the
// sign e = -y first ("pid"), then the series blocks by name.
std::vector<ControllerBlock> BuildDiscreteChain(const ControllerSpec& spec, double omega) {
  CheckDigitalChain(spec);
  const double T = spec.digital.SamplePeriod();
  std::optional<StateSpace> pid;
  std::vector<ControllerBlock> chain(1);
  for (const Block& b : Chain(spec, omega)) {
    StateSpace g = AsContinuous(Tustin(b.realize(), T, PrewarpAt(spec.digital, b.w_char)));
    if (!b.pid)
      chain.push_back({b.name, std::move(g)});
    else
      pid = pid ? Parallel(*pid, g) : std::move(g);
  }
  pid->C = -pid->C;  // CheckController: at least one of P, I, D
  pid->D = -pid->D;
  chain.front() = {"pid", std::move(*pid)};
  return chain;
}

}  // namespace

std::vector<ControllerBlock> DiscreteChain(const ControllerSpec& spec, double omega) {
  return BuildDiscreteChain(spec, omega);
}

DiscreteStateSpace DiscretizeController(const ControllerSpec& spec, double omega) {
  const std::vector<ControllerBlock> chain = DiscreteChain(spec, omega);
  StateSpace g = chain.front().system;
  for (size_t k = 1; k < chain.size(); ++k) g = Series(g, chain[k].system);
  return WithPeriod(std::move(g), spec.digital.SamplePeriod());
}

Eigen::VectorXd TransferDiscreteControllerStates(const ControllerSpec& spec, double omega_from,
                                                 double omega_to, const Eigen::VectorXd& x,
                                                 double e) {
  return CarryChainStates(DiscreteChain(spec, omega_from), DiscreteChain(spec, omega_to), x, e,
                          true);
}

Complex DiscreteControllerTf(const ControllerSpec& spec, double omega, Complex z) {
  return DiscreteControllerTf(spec, omega, std::vector<Complex>{z}).front();
}

std::vector<Complex> DiscreteControllerTf(const ControllerSpec& spec, double omega,
                                          const std::vector<Complex>& zs) {
  CheckDigitalChain(spec);
  const double T = spec.digital.SamplePeriod();
  const std::vector<Block> chain = Chain(spec, omega);
  std::vector<Complex> out;
  out.reserve(zs.size());
  for (const Complex z : zs) {
    Complex pid = 0.0, series = 1.0;
    for (const Block& b : chain) {
      const Complex s =
          TustinConstant(T, PrewarpAt(spec.digital, b.w_char)) * (z - 1.0) / (z + 1.0);
      if (b.pid)
        pid += b.tf(s);
      else
        series *= b.tf(s);
    }
    out.push_back(-pid * series);
  }
  return out;
}

Complex SampledDataFactor(const DigitalSpec& d, double w) {
  if (!d.enabled()) return 1.0;
  const double T = d.SamplePeriod(), x = 0.5 * w * T;
  // sin(x) / x loses nothing to cancellation, but x = 0 needs the limit.
  const double sinc = std::abs(x) < 1e-8 ? 1.0 - x * x / 6.0 : std::sin(x) / x;
  return sinc * std::polar(1.0, -w * (0.5 * T + d.computation_delay));
}

std::vector<ControllerCorner> ControllerCorners(const ControllerSpec& spec,
                                                std::optional<double> omega) {
  std::vector<ControllerCorner> out;
  const auto add = [&out](std::string block, double w, bool tracking = false) {
    if (w > 0) out.push_back({std::move(block), w, tracking});
  };
  if (spec.kp != 0 && spec.tau_p > 0) add("P roll-off", 1.0 / spec.tau_p);
  if (spec.kd != 0 && spec.tau_d > 0) add("D roll-off", 1.0 / spec.tau_d);
  for (size_t i = 0; i < spec.leads.size(); ++i) {
    const LeadSpec& l = spec.leads[i];
    const bool by_centre = l.centre > 0;
    const double r = by_centre && l.gain > 0 ? std::sqrt(l.gain) : 1.0;
    add(fmt::format("lead {} zero", i + 1), by_centre ? l.centre / r : -l.z0);
    add(fmt::format("lead {} pole", i + 1), by_centre ? l.centre * r : -l.p0);
  }
  for (size_t i = 0; i < spec.notches.size(); ++i) {
    const NotchSpec& n = spec.notches[i];
    if (omega) {
      if (n.OnAt(*omega, spec.min_tracking_frequency))
        add(NotchName(n, i) + " centre", n.CentreAt(*omega), n.tracking);
    } else if (!n.tracking) {
      add(NotchName(n, i) + " centre", n.centre);
    }
  }
  if (spec.lowpass > 0) add("low-pass corner", spec.lowpass);
  if (spec.digital.enabled() && spec.digital.anti_alias_hz > 0)
    add("anti-alias corner", kTwoPi * spec.digital.anti_alias_hz);
  return out;
}

std::vector<std::string> NyquistWarnings(const ControllerSpec& spec, double omega) {
  std::vector<std::string> out;
  if (!spec.digital.enabled()) return out;
  const double T = spec.digital.SamplePeriod(), nyquist = kPi / T;
  const std::string nyq = FormatHz(nyquist / kTwoPi);
  const std::string rate = FormatHz(spec.digital.sample_rate_hz);
  const std::string speed = fmt::format("{:.0f} rev/min", omega * 60.0 / kTwoPi);
  for (const ControllerCorner& c : ControllerCorners(spec, omega)) {
    if (c.w < nyquist) continue;
    out.push_back(fmt::format("{} at {}{} is at or above the Nyquist frequency {} (sample rate {})",
                              c.block, FormatHz(c.w / kTwoPi),
                              c.tracking ? " (at " + speed + ")" : "", nyq, rate));
  }
  if (!spec.digital.prewarp) return out;
  for (const Block& b : Chain(spec, omega)) {
    if (!(b.w_char >= kPrewarpLimit * nyquist)) continue;
    out.push_back(fmt::format(
        "{} (characteristic frequency {} at {}) could not be prewarped: at or above {} of the "
        "Nyquist frequency {}; discretised by the plain bilinear transform, so it appears at {}",
        b.name, FormatHz(b.w_char / kTwoPi), speed, kPrewarpLimit, nyq,
        FormatHz(2.0 / T * std::atan(0.5 * b.w_char * T) / kTwoPi)));
  }
  return out;
}

}  // namespace ambsynth
