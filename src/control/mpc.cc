#include "ambsynth/control/mpc.h"

#include <fmt/format.h>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <cmath>
#include <stdexcept>

namespace ambsynth {
namespace {

// min 1/2 z^T H z + g^T z  s.t.  lo <= G z <= hi,  zl <= z <= zu (dense).
class Qp : public Ipopt::TNLP {
 public:
  Qp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& G,
     const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const Eigen::VectorXd& zl,
     const Eigen::VectorXd& zu, Eigen::VectorXd* z, Ipopt::SolverReturn* status)
      : H_(H), g_(g), G_(G), lo_(lo), hi_(hi), zl_(zl), zu_(zu), z_(z), status_(status) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Ipopt::Index>(H_.rows());
    m = static_cast<Ipopt::Index>(G_.rows());
    nnz_jac = n * m;
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      xl[i] = std::max(zl_(i), -1e19);
      xu[i] = std::min(zu_(i), 1e19);
    }
    for (Ipopt::Index j = 0; j < m; ++j) {
      gl[j] = std::max(lo_(j), -1e19);
      gu[j] = std::min(hi_(j), 1e19);
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    for (Ipopt::Index i = 0; i < n; ++i) x[i] = 0.0;
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    const Eigen::Map<const Eigen::VectorXd> z(x, n);
    f = 0.5 * z.dot(H_ * z) + g_.dot(z);
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* gr) override {
    const Eigen::Map<const Eigen::VectorXd> z(x, n);
    Eigen::Map<Eigen::VectorXd>(gr, n) = H_ * z + g_;
    return true;
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* gv) override {
    const Eigen::Map<const Eigen::VectorXd> z(x, n);
    Eigen::Map<Eigen::VectorXd>(gv, m) = G_ * z;
    return true;
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* irow, Ipopt::Index* jcol, Ipopt::Number* values) override {
    for (Ipopt::Index j = 0, k = 0; j < m; ++j)
      for (Ipopt::Index i = 0; i < n; ++i, ++k) {
        if (values)
          values[k] = G_(j, i);
        else
          irow[k] = j, jcol[k] = i;
      }
    return true;
  }
  bool eval_h(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* irow, Ipopt::Index* jcol,
              Ipopt::Number* values) override {
    Ipopt::Index k = 0;
    for (Ipopt::Index i = 0; i < n; ++i)
      for (Ipopt::Index j = 0; j <= i; ++j, ++k) {
        if (values)
          values[k] = obj_factor * H_(i, j);
        else
          irow[k] = i, jcol[k] = j;
      }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    *z_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    *status_ = status;
  }

 private:
  const Eigen::MatrixXd& H_;
  const Eigen::VectorXd& g_;
  const Eigen::MatrixXd& G_;
  const Eigen::VectorXd &lo_, &hi_, &zl_, &zu_;
  Eigen::VectorXd* z_;
  Ipopt::SolverReturn* status_;
};

}  // namespace

Mpc::Mpc(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C, MpcOptions o)
    : A_(std::move(A)), B_(std::move(B)), C_(std::move(C)), o_(o) {
  n_ = static_cast<int>(A_.rows());
  m_ = static_cast<int>(B_.cols());
  p_ = static_cast<int>(C_.rows());
  if (A_.cols() != n_ || B_.rows() != n_ || C_.cols() != n_ || n_ == 0 || m_ == 0 || p_ == 0)
    throw std::invalid_argument("MPC: inconsistent plant sizes (A n x n, B n x m, C p x n)");
  if (o_.prediction_horizon < 1)
    throw std::invalid_argument(fmt::format(
        "MPC: the prediction horizon must be at least 1 (got {})", o_.prediction_horizon));
  if (o_.control_horizon < 1 || o_.control_horizon > o_.prediction_horizon)
    throw std::invalid_argument(
        fmt::format("MPC: the control horizon must be in [1, {}] (the prediction horizon; got {})",
                    o_.prediction_horizon, o_.control_horizon));
  if (!(o_.output_weight > 0))
    throw std::invalid_argument(
        fmt::format("MPC: the output weight must be positive (got {})", o_.output_weight));
  if (!(o_.move_weight >= 0))
    throw std::invalid_argument(
        fmt::format("MPC: the move weight must be >= 0 (got {})", o_.move_weight));
  if (!(o_.u_min <= o_.u_max))
    throw std::invalid_argument(fmt::format("MPC: u_min {} is above u_max {}", o_.u_min, o_.u_max));
  if (!(o_.du_max > 0))
    throw std::invalid_argument(fmt::format("MPC: du_max must be positive (got {})", o_.du_max));
  const int na = n_ + p_, np = o_.prediction_horizon, nc = o_.control_horizon;
  Eigen::MatrixXd Aa = Eigen::MatrixXd::Zero(na, na), Ba(na, m_),
                  Ca = Eigen::MatrixXd::Zero(p_, na);
  Aa.topLeftCorner(n_, n_) = A_;
  Aa.bottomLeftCorner(p_, n_) = C_ * A_;
  Aa.bottomRightCorner(p_, p_).setIdentity();
  Ba.topRows(n_) = B_;
  Ba.bottomRows(p_) = C_ * B_;
  Ca.rightCols(p_).setIdentity();
  F_.resize(np * p_, na);
  Phi_ = Eigen::MatrixXd::Zero(np * p_, nc * m_);
  std::vector<Eigen::MatrixXd> CAB;  // Ca Aa^k Ba, k = 0..np-1
  Eigen::MatrixXd CAk = Ca;          // Ca Aa^k
  for (int i = 0; i < np; ++i) {
    CAB.push_back(CAk * Ba);
    CAk = CAk * Aa;
    F_.block(i * p_, 0, p_, na) = CAk;  // Ca Aa^(i+1)
  }
  for (int i = 0; i < np; ++i)
    for (int j = 0; j <= i && j < nc; ++j) Phi_.block(i * p_, j * m_, p_, m_) = CAB[i - j];
  H_ = 2.0 * (o_.output_weight * Phi_.transpose() * Phi_ +
              o_.move_weight * Eigen::MatrixXd::Identity(nc * m_, nc * m_));
}

Eigen::VectorXd Mpc::Gradient(const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev,
                              const Eigen::VectorXd& reference) const {
  if (x.size() != n_ || x_prev.size() != n_ || reference.size() != p_)
    throw std::invalid_argument("MPC: state or reference of the wrong size");
  Eigen::VectorXd xa(n_ + p_);
  xa.head(n_) = x - x_prev;
  xa.tail(p_) = C_ * x;
  const Eigen::VectorXd Rs = reference.replicate(o_.prediction_horizon, 1);
  return -2.0 * o_.output_weight * Phi_.transpose() * (Rs - F_ * xa);
}

Eigen::VectorXd Mpc::Unconstrained(const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev,
                                   const Eigen::VectorXd& reference) const {
  return H_.ldlt().solve(-Gradient(x, x_prev, reference));
}

Mpc::Move Mpc::Step(const Eigen::VectorXd& x, const Eigen::VectorXd& x_prev,
                    const Eigen::VectorXd& u_prev, const Eigen::VectorXd& reference) const {
  if (u_prev.size() != m_) throw std::invalid_argument("MPC: u_prev of the wrong size");
  Move out;
  const Eigen::VectorXd g = Gradient(x, x_prev, reference);
  const int nc = o_.control_horizon, nz = nc * m_;
  const bool limits = o_.u_min > -1e299 || o_.u_max < 1e299 || o_.du_max < 1e299;
  if (!limits) {
    out.du = H_.ldlt().solve(-g);
  } else {
    // u[k+j] - u[k-1] = sum_{i <= j} du[k+i]: rows of a block lower triangle.
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nz, nz);
    for (int j = 0; j < nc; ++j)
      for (int i = 0; i <= j; ++i) G.block(j * m_, i * m_, m_, m_).setIdentity();
    Eigen::VectorXd lo(nz), hi(nz);
    for (int j = 0; j < nc; ++j) {
      lo.segment(j * m_, m_) = (o_.u_min - u_prev.array()).matrix();
      hi.segment(j * m_, m_) = (o_.u_max - u_prev.array()).matrix();
    }
    const Eigen::VectorXd zl = Eigen::VectorXd::Constant(nz, -o_.du_max);
    const Eigen::VectorXd zu = Eigen::VectorXd::Constant(nz, o_.du_max);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(nz);
    Ipopt::SolverReturn status = Ipopt::UNASSIGNED;
    Ipopt::SmartPtr<Ipopt::TNLP> qp = new Qp(H_, g, G, lo, hi, zl, zu, &z, &status);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetNumericValue("tol", 1e-12);
    app->Options()->SetStringValue("mehrotra_algorithm", "yes");
    app->Options()->SetStringValue("jac_c_constant", "yes");
    app->Options()->SetStringValue("jac_d_constant", "yes");
    app->Options()->SetStringValue("hessian_constant", "yes");
    if (app->Initialize() != Ipopt::Solve_Succeeded)
      throw std::runtime_error("MPC: Ipopt initialisation failed");
    app->OptimizeTNLP(qp);
    if (status != Ipopt::SUCCESS && status != Ipopt::STOP_AT_ACCEPTABLE_POINT)
      throw std::runtime_error(
          fmt::format("MPC: the QP was not solved (Ipopt status {})", static_cast<int>(status)));
    out.du = z;
    out.constrained = true;
    out.status = status == Ipopt::SUCCESS ? "solved" : "acceptable";
  }
  out.u = u_prev + out.du.head(m_);
  if (limits) out.u = out.u.cwiseMax(o_.u_min).cwiseMin(o_.u_max);  // rounding of the QP
  return out;
}

}  // namespace ambsynth
