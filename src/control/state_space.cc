#include "ambsynth/control/state_space.h"

#include <fmt/format.h>

#include <stdexcept>

namespace ambsynth {

namespace {

// A StateSpace whose matrices are consistently sized (n states, m inputs, p outputs).
void CheckShape(const StateSpace& g, const char* what) {
  const Eigen::Index n = g.A.rows(), m = g.D.cols(), p = g.D.rows();
  if (g.A.cols() != n || g.B.rows() != n || g.B.cols() != m || g.C.rows() != p || g.C.cols() != n)
    throw std::invalid_argument(
        fmt::format("{}: inconsistent state-space matrices (A {}x{}, B {}x{}, C {}x{}, D {}x{})",
                    what, g.A.rows(), g.A.cols(), g.B.rows(), g.B.cols(), g.C.rows(), g.C.cols(),
                    g.D.rows(), g.D.cols()));
}

}  // namespace

Eigen::MatrixXcd StateSpace::Response(std::complex<double> s) const {
  const Eigen::MatrixXcd d = D.cast<std::complex<double>>();
  const Eigen::Index n = A.rows();
  if (n == 0) return d;
  Eigen::MatrixXcd m = -A.cast<std::complex<double>>();
  m.diagonal().array() += s;
  const Eigen::MatrixXcd x = m.partialPivLu().solve(B.cast<std::complex<double>>());
  return C.cast<std::complex<double>>() * x + d;
}

StateSpace StaticGain(double k) {
  StateSpace g;
  g.A = Eigen::MatrixXd(0, 0);
  g.B = Eigen::MatrixXd(0, 1);
  g.C = Eigen::MatrixXd(1, 0);
  g.D = Eigen::MatrixXd::Constant(1, 1, k);
  return g;
}

StateSpace Series(const StateSpace& first, const StateSpace& second) {
  CheckShape(first, "series");
  CheckShape(second, "series");
  if (first.outputs() != second.inputs())
    throw std::invalid_argument(
        fmt::format("series: the first system has {} outputs but the second {} inputs",
                    first.outputs(), second.inputs()));
  const int n1 = first.states(), n2 = second.states();
  const int m = first.inputs(), p = second.outputs();
  StateSpace g;
  g.A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  g.A.topLeftCorner(n1, n1) = first.A;
  g.A.bottomLeftCorner(n2, n1) = second.B * first.C;
  g.A.bottomRightCorner(n2, n2) = second.A;
  g.B = Eigen::MatrixXd(n1 + n2, m);
  g.B.topRows(n1) = first.B;
  g.B.bottomRows(n2) = second.B * first.D;
  g.C = Eigen::MatrixXd(p, n1 + n2);
  g.C.leftCols(n1) = second.D * first.C;
  g.C.rightCols(n2) = second.C;
  g.D = second.D * first.D;
  return g;
}

StateSpace Parallel(const StateSpace& a, const StateSpace& b) {
  CheckShape(a, "parallel");
  CheckShape(b, "parallel");
  if (a.inputs() != b.inputs() || a.outputs() != b.outputs())
    throw std::invalid_argument(
        fmt::format("parallel: the systems differ in size ({} x {} and {} x {} outputs x inputs)",
                    a.outputs(), a.inputs(), b.outputs(), b.inputs()));
  const int na = a.states(), nb = b.states();
  const int m = a.inputs(), p = a.outputs();
  StateSpace g;
  g.A = Eigen::MatrixXd::Zero(na + nb, na + nb);
  g.A.topLeftCorner(na, na) = a.A;
  g.A.bottomRightCorner(nb, nb) = b.A;
  g.B = Eigen::MatrixXd(na + nb, m);
  g.B.topRows(na) = a.B;
  g.B.bottomRows(nb) = b.B;
  g.C = Eigen::MatrixXd(p, na + nb);
  g.C.leftCols(na) = a.C;
  g.C.rightCols(nb) = b.C;
  g.D = a.D + b.D;
  return g;
}

}  // namespace ambsynth
