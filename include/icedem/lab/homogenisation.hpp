#pragma once
/// \file homogenisation.hpp
/// Static homogenisation of the bonded HCP lattice with icedem's own laws
/// (docs/calibration.md §1): the linearised bond (normal Kn, shear Ks on the
/// contact points, twist ks_b J, bending kn_b I) and, on pairs that close,
/// the contact in parallel (Kn, Ks again). The energy of a periodic cell is a
/// quadratic form in the macroscopic strain and the particles' fluctuation
/// displacements and rotations; minimising over the latter (a Schur
/// complement, Eigen) gives the effective stiffness. Independent of the
/// solver's kernels: the lab tests check the kernels against it.
#include "icedem/model_parameters.hpp"

namespace icedem {

/// Effective elastic constants of the infinite lattice (the 4-element
/// orthorhombic cell, periodic in x, y, z).
struct BulkModuli {
  double youngs[3];       ///< E along x, y, z in tension [Pa]
  double compression[3];  ///< E along x, y, z in uniaxial compression (contacts closed) [Pa]
  double poisson[3][3];   ///< nu_ab = -eps_b / eps_a under stress along a (tension) [-]
  double shear[3];        ///< G_yz, G_xz, G_xy [Pa]
  double density;         ///< mass per lattice volume D^3 / sqrt(2) per element [kg/m^3]
};

BulkModuli bulkModuli(const ModelParameters& m);

/// Effective stiffness of an infinite bar along `axis` (0 x, 1 y, 2 z)
/// whose cross-section is a specimen's (n1 x n2 lattice sites: rows x layers
/// for x, columns x layers for y, columns x rows for z), free lateral
/// surfaces, periodic along the axis.
struct BarStiffness {
  double youngs;  ///< axial force over the nominal area per unit strain [Pa]
  double area;    ///< nominal area: n1 n2 elements of D^3 / sqrt(2) per period [m^2]
  /// EI for deflection along the first and second lateral axis under a
  /// positive curvature (u_t = kappa s^2 / 2, kappa > 0: the side of larger
  /// t in compression, contacts closed there) [N m^2].
  double bending[2];
  double hogging[2];  ///< the same under a negative curvature [N m^2]
};

/// `compression` closes the contacts of the pairs that shorten (found
/// iteratively; the bending stiffnesses always close the compressed side's).
BarStiffness barStiffness(const ModelParameters& m, int axis, int n1, int n2, bool compression);

/// The lattice volume of one element, D^3 / sqrt(2) [m^3] (physics.md §1:
/// layer spacing D sqrt(2/3) times the in-plane cell sqrt(3)/2 D^2).
double elementVolume(const ModelParameters& m);

}  // namespace icedem
