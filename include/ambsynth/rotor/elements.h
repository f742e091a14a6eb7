// Finite elements of the rotor layer, each computing its local matrices.
//
// Global DOF order per node: [x, y, a, b] where x, y are translations (m)
// normal to the shaft axis z, a is the rotation about x and b the rotation
// about y (rad). Small rotations: b = +dx/dz, a = -dy/dz (right-hand rule).
// Spin is about +z; forward whirl is x -> y (counter-clockwise seen from +z).
//
// Equation of motion: M q'' + (C + Omega G) q' + K q = f, with G
// skew-symmetric. For a rigid disk with polar and diametral inertias Ip, Id:
//   Id a'' + Omega Ip b' = Ma,   Id b'' - Omega Ip a' = Mb,
// i.e. G(a,b) = +Ip, G(b,a) = -Ip (forward conical whirl is stiffened).
//
// Beam element: Timoshenko, two nodes, shear-deformable, cubic
// interdependent interpolation (Friswell, Penny, Garvey & Lees, "Dynamics of
// Rotating Machines", CUP 2010, sec. 5.4). Planar matrices for DOFs
// (w1, phi1, w2, phi2) with phi = dw/dz in the bending-only limit, Phi =
// 12 E I / (kappa G A L^2):
//   K  = E I / ((1+Phi) L^3) [12, 6L, -12, 6L; 6L, (4+Phi)L^2, -6L, (2-Phi)L^2; ...]
//   Mt = rho A L / (840 (1+Phi)^2) [m1 m2 m3 m4; ...]       (translational)
//   Mr = rho I / (30 L (1+Phi)^2) [36 m7 -36 m7; ...]        (rotary)
//   G  couples the x-z and y-z planes with 2 Mr (Ip = 2 I for a tube).
// The x-z plane uses (x, b); the y-z plane uses (y, -a).
// The lumped mass option puts half of the element's translational mass and
// half of its slice rotary inertia (rho I L / 2, polar rho Ip L / 2) on each
// node, the diagonal model of the `002` seed.
#pragma once

#include <Eigen/Dense>

namespace ambsynth {

enum class MassModel { kConsistent, kLumped };

/// Circular (solid or hollow) cross-section.
struct TubeSection {
  double outer_diameter = 0.0;  ///< m, > 0
  double inner_diameter = 0.0;  ///< m, 0 for solid, < outer_diameter

  double Area() const;          ///< m^2
  double SecondMoment() const;  ///< m^4, diametral I (Ip = 2 I)
  /// Cowper's shear coefficient of a hollow circle for Poisson ratio nu.
  double CowperShearCoefficient(double nu) const;
};

/// Beam material.
struct BeamMaterial {
  double E = 0.0;        ///< Young's modulus, Pa
  double G = 0.0;        ///< shear modulus, Pa
  double density = 0.0;  ///< kg/m^3
};

/// Local matrices of one element in global DOF order (8x8 for two nodes).
struct ElementMatrices {
  Eigen::Matrix<double, 8, 8> M = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 8> K = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 8> G = Eigen::Matrix<double, 8, 8>::Zero();
};

/// Timoshenko beam element of length `length` (m). shear_coefficient <= 0
/// selects Cowper's value; a very large value gives Euler-Bernoulli.
ElementMatrices TimoshenkoBeam(double length, const TubeSection& section,
                               const BeamMaterial& material, MassModel mass_model,
                               double shear_coefficient = 0.0);

/// Rigid disk (4x4 in [x, y, a, b]): mass m (kg), diametral Id and polar Ip (kg m^2).
struct DiskMatrices {
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  Eigen::Matrix4d G = Eigen::Matrix4d::Zero();
};
DiskMatrices RigidDisk(double mass, double Id, double Ip);

}  // namespace ambsynth
