// Linear model predictive control in the incremental form (the `003` seed's
// eqs. 60-68, re-derived: the OCR keeps the structure, not the algebra).
//
// Plant, sampled (period T): x[k+1] = A x[k] + B u[k], y[k] = C x[k].
// Augmented state xa = [x[k] - x[k-1]; y[k]] and input move du[k] = u[k] - u[k-1]:
//
//   xa[k+1] = Aa xa[k] + Ba du[k],   y[k] = Ca xa[k],
//   Aa = [A 0; C A I],  Ba = [B; C B],  Ca = [0 I].
//
// Over the prediction horizon Np with Nc moves (du beyond Nc is zero):
//
//   Y = F xa[k] + Phi dU,   F = [Ca Aa; Ca Aa^2; ...; Ca Aa^Np],
//   Phi block (i, j) = Ca Aa^(i-j) Ba for i >= j (1-based), else 0,
//
// and the cost J = (Rs - Y)^T Q (Rs - Y) + dU^T R dU (Q = q I, R = r I; Rs
// the reference held over the horizon, eq. 62), whose unconstrained minimum
// is (eq. 68)
//
//   dU = (Phi^T Q Phi + R)^-1 Phi^T Q (Rs - F xa[k]).
//
// Limits: u_min <= u[k-1] + (du[k] + ... + du[k+j]) <= u_max for j < Nc (the
// amplifier's current or voltage) and |du| <= du_max: a convex QP in dU,
//   min 1/2 dU^T H dU + g^T dU,  H = 2 (Phi^T Q Phi + R),  g = -2 Phi^T Q (Rs - F xa),
// solved by Ipopt (interior point; exact constant Hessian and Jacobian). Only
// the first move is applied (receding horizon). The incremental form has
// integral action: a constant disturbance leaves no steady offset.
#pragma once

#include <Eigen/Dense>
#include <string>

namespace ambsynth {

struct MpcOptions {
  int prediction_horizon = 20;           ///< Np (samples), >= 1
  int control_horizon = 5;               ///< Nc, 1 <= Nc <= Np
  double output_weight = 1.0;            ///< q > 0
  double move_weight = 0.1;              ///< r >= 0 (r = 0 needs Phi^T Phi nonsingular)
  double u_min = -1e300, u_max = 1e300;  ///< per input
  double du_max = 1e300;                 ///< |du| per move and input
};

class Mpc {
 public:
  /// Discrete plant (A, B, C) and options; throws std::invalid_argument for
  /// a horizon < 1, Nc > Np, q <= 0, r < 0, u_min > u_max, du_max <= 0 or
  /// inconsistent sizes.
  Mpc(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C, MpcOptions options);

  struct Move {
    Eigen::VectorXd du;        ///< the whole sequence dU (Nc x inputs, move-major)
    Eigen::VectorXd u;         ///< the input to apply now, u[k-1] + du[k]
    bool constrained = false;  ///< solved as a QP (some limit given)
    std::string status;        ///< Ipopt's, when constrained
  };
  /// The move at state x[k] (x_prev = x[k-1]), input u_prev = u[k-1] and a
  /// reference r held over the horizon.
  Move Step(const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev, const Eigen::VectorXd& u_prev,
            const Eigen::VectorXd& reference) const;
  /// The unconstrained optimum (eq. 68) at the same arguments.
  Eigen::VectorXd Unconstrained(const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev,
                                const Eigen::VectorXd& reference) const;

  const Eigen::MatrixXd& F() const { return F_; }
  const Eigen::MatrixXd& Phi() const { return Phi_; }

 private:
  Eigen::VectorXd Gradient(const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev,
                           const Eigen::VectorXd& reference) const;
  Eigen::MatrixXd A_, B_, C_;
  MpcOptions o_;
  int n_ = 0, m_ = 0, p_ = 0;
  Eigen::MatrixXd F_, Phi_, H_;
};

}  // namespace ambsynth
