#include "ambsynth/rotor/elements.h"

#include <cmath>

#include "ambsynth/core/errors.h"
#include "ambsynth/core/units.h"

namespace ambsynth {

double TubeSection::Area() const {
  return kPi / 4.0 * (outer_diameter * outer_diameter - inner_diameter * inner_diameter);
}
double TubeSection::SecondMoment() const {
  return kPi / 64.0 * (std::pow(outer_diameter, 4) - std::pow(inner_diameter, 4));
}
double TubeSection::CowperShearCoefficient(double nu) const {
  // Cowper (1966), hollow circular section, m = di/do.
  double m = inner_diameter / outer_diameter;
  double m2 = m * m;
  double a = (1.0 + m2) * (1.0 + m2);
  return 6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m2);
}

namespace {

using Mat4 = Eigen::Matrix4d;

// Selection of the planar DOFs (w1, phi1, w2, phi2) from the 8 global DOFs.
// x-z plane: w = x (index 0), phi = b (index 3).  y-z plane: w = y (1), phi = -a (2).
Eigen::Matrix<double, 4, 8> PlaneX() {
  Eigen::Matrix<double, 4, 8> T = Eigen::Matrix<double, 4, 8>::Zero();
  T(0, 0) = 1.0;
  T(1, 3) = 1.0;
  T(2, 4) = 1.0;
  T(3, 7) = 1.0;
  return T;
}
Eigen::Matrix<double, 4, 8> PlaneY() {
  Eigen::Matrix<double, 4, 8> T = Eigen::Matrix<double, 4, 8>::Zero();
  T(0, 1) = 1.0;
  T(1, 2) = -1.0;
  T(2, 5) = 1.0;
  T(3, 6) = -1.0;
  return T;
}

}  // namespace

ElementMatrices TimoshenkoBeam(double L, const TubeSection& s, const BeamMaterial& mat,
                               MassModel mass_model, double shear_coefficient) {
  AMB_CHECK(L > 0.0, "element length must be positive");
  AMB_CHECK(
      s.outer_diameter > 0.0 && s.inner_diameter >= 0.0 && s.inner_diameter < s.outer_diameter,
      "bad section");
  const double A = s.Area();
  const double I = s.SecondMoment();
  const double rho = mat.density;
  const double E = mat.E;
  double kappa = shear_coefficient;
  if (kappa <= 0.0) {
    const double nu = E / (2.0 * mat.G) - 1.0;
    kappa = s.CowperShearCoefficient(nu);
  }
  const double phi = 12.0 * E * I / (kappa * mat.G * A * L * L);
  const double d = 1.0 + phi;
  const double L2 = L * L;

  Mat4 k;
  k << 12, 6 * L, -12, 6 * L,                         //
      6 * L, (4 + phi) * L2, -6 * L, (2 - phi) * L2,  //
      -12, -6 * L, 12, -6 * L,                        //
      6 * L, (2 - phi) * L2, -6 * L, (4 + phi) * L2;
  k *= E * I / (d * L2 * L);

  Mat4 mt, mr;
  if (mass_model == MassModel::kConsistent) {
    const double p2 = phi * phi;
    const double m1 = 312 + 588 * phi + 280 * p2;
    const double m2 = (44 + 77 * phi + 35 * p2) * L;
    const double m3 = 108 + 252 * phi + 140 * p2;
    const double m4 = -(26 + 63 * phi + 35 * p2) * L;
    const double m5 = (8 + 14 * phi + 7 * p2) * L2;
    const double m6 = -(6 + 14 * phi + 7 * p2) * L2;
    mt << m1, m2, m3, m4,  //
        m2, m5, -m4, m6,   //
        m3, -m4, m1, -m2,  //
        m4, m6, -m2, m5;
    mt *= rho * A * L / (840.0 * d * d);
    const double m7 = (3 - 15 * phi) * L;
    const double m8 = (4 + 5 * phi + 10 * p2) * L2;
    const double m9 = (-1 - 5 * phi + 5 * p2) * L2;
    mr << 36, m7, -36, m7,  //
        m7, m8, -m7, m9,    //
        -36, -m7, 36, -m7,  //
        m7, m9, -m7, m8;
    mr *= rho * I / (30.0 * L * d * d);
  } else {
    mt.setZero();
    mt(0, 0) = mt(2, 2) = 0.5 * rho * A * L;
    mr.setZero();
    mr(1, 1) = mr(3, 3) = 0.5 * rho * I * L;
  }

  const auto TX = PlaneX();
  const auto TY = PlaneY();
  ElementMatrices e;
  e.K = TX.transpose() * k * TX + TY.transpose() * k * TY;
  e.M = TX.transpose() * (mt + mr) * TX + TY.transpose() * (mt + mr) * TY;
  // Polar inertia of a circular tube is twice the diametral one.
  const Mat4 p = 2.0 * mr;
  e.G = TX.transpose() * p * TY - TY.transpose() * p * TX;
  return e;
}

DiskMatrices RigidDisk(double mass, double Id, double Ip) {
  DiskMatrices d;
  d.M(0, 0) = d.M(1, 1) = mass;
  d.M(2, 2) = d.M(3, 3) = Id;
  d.G(2, 3) = Ip;
  d.G(3, 2) = -Ip;
  return d;
}

}  // namespace ambsynth
