// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file operators.h
/// Discrete Laplace-Beltrami operator: cotangent Laplacian and barycentric mass.

#include <specsimp/mesh.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace specsimp {

/// Bound on the cotangent of a corner: a triangle with a corner beyond it (an angle
/// within about 1e-6 radians of 0 or pi) is treated as degenerate.
inline constexpr double kMaxCotangent = 1e6;

/// Cotangent Laplacian (Eqs. 2.2-2.3), positive semi-definite sign convention:
/// L_ij = -w_ij for an edge, L_ii = sum_k w_ik, w_ij = (cot a_ij + cot b_ij) / 2;
/// a boundary edge has a single angle. Rows sum to zero. Degenerate faces (zero area,
/// or a needle with a corner cotangent beyond kMaxCotangent, see face_cotangents) add
/// nothing, so L stays positive semi-definite on meshes with such faces.
/// @return #V by #V symmetric sparse matrix
Eigen::SparseMatrix<double> cotan_laplacian(const Mesh& mesh);

/// Barycentric lumped mass (Eq. 2.4): A_i = one third of the area of the faces at i.
/// @return #V diagonal entries of M (sum = surface area)
Eigen::VectorXd barycentric_mass(const Mesh& mesh);

/// Mean curvature H_i = (M^-1 L V)_i . n_i / 2 at every vertex (L the positive
/// semi-definite cotan Laplacian, M the barycentric mass, n_i the unit area-weighted vertex
/// normal): 1/r on a sphere of radius r with outward (counter-clockwise) faces, negative in
/// saddles' concave direction. NaN at a vertex of zero mass or zero normal. Scales as
/// 1/length (apply to unit_area_copy() for scale-free values).
/// @return #V values
Eigen::VectorXd mean_curvature(const Mesh& mesh);

/// Cotangent of the angle at `a` in triangle (a, b, c), clamped to +-kMaxCotangent for
/// degenerate triangles.
double cotangent(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// The cotangents of the three corners of triangle (p0, p1, p2) (cot[c]: the angle at
/// p_c, computed as cotangent(p_c, p_c+1, p_c+2)). Returns false, with cot zero, when the
/// triangle is degenerate: a corner with zero cross product or |cot| > kMaxCotangent.
bool face_cotangents(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                     const Eigen::Vector3d& p2, Eigen::Vector3d* cot);

/// Throws InputError when cotan_laplacian() is zero on a whole connected component: every
/// face of it is degenerate in face_cotangents()'s sense (a needle with corners within
/// about 1e-6 radians of 0 or pi, at any scale). Such a component has no spectrum to
/// keep or to compare; its eigenvalues would all be zero.
void check_laplacian_defined(const Mesh& mesh);

}  // namespace specsimp
