#pragma once
/// @file operators.h
/// Discrete Laplace-Beltrami operator: cotangent Laplacian and barycentric mass.

#include <specsimp/mesh.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace specsimp {

/// Cotangent Laplacian (Eqs. 2.2-2.3), positive semi-definite sign convention:
/// L_ij = -w_ij for an edge, L_ii = sum_k w_ik, w_ij = (cot a_ij + cot b_ij) / 2;
/// a boundary edge has a single angle. Rows sum to zero.
/// @return #V by #V symmetric sparse matrix
Eigen::SparseMatrix<double> cotan_laplacian(const Mesh& mesh);

/// Barycentric lumped mass (Eq. 2.4): A_i = one third of the area of the faces at i.
/// @return #V diagonal entries of M (sum = surface area)
Eigen::VectorXd barycentric_mass(const Mesh& mesh);

/// Cotangent of the angle at `a` in triangle (a, b, c), clamped to +-1e6 for
/// degenerate triangles.
double cotangent(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace specsimp
