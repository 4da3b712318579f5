// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/errors.h>
#include <specsimp/operators.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace specsimp {

double cotangent(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d u = b - a, v = c - a;
  const double cross = u.cross(v).norm();
  const double dot = u.dot(v);
  if (!(cross > 0)) return dot >= 0 ? kMaxCotangent : -kMaxCotangent;
  return std::clamp(dot / cross, -kMaxCotangent, kMaxCotangent);
}

bool face_cotangents(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                     const Eigen::Vector3d& p2, Eigen::Vector3d* cot) {
  const Eigen::Vector3d* p[3] = {&p0, &p1, &p2};
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector3d u = *p[(c + 1) % 3] - *p[c], v = *p[(c + 2) % 3] - *p[c];
    const double cross = u.cross(v).norm();
    const double value = u.dot(v) / cross;
    // A corner with no area, or an angle so close to 0 or pi that its cotangent exceeds
    // the bound: the triangle is numerically degenerate.
    if (!(cross > 0) || !(std::abs(value) <= kMaxCotangent)) {
      cot->setZero();
      return false;
    }
    (*cot)[c] = value;
  }
  return true;
}

Eigen::SparseMatrix<double> cotan_laplacian(const Mesh& mesh) {
  const Index n = mesh.num_vertices();
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(mesh.num_faces()) * 12);
  Eigen::Vector3d cot;
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    // A degenerate face adds nothing: its stiffness matrix has no limit, and clamped
    // cotangents would make L indefinite (huge negative eigenvalues).
    if (!face_cotangents(mesh.V.row(mesh.F(f, 0)).transpose(), mesh.V.row(mesh.F(f, 1)).transpose(),
                         mesh.V.row(mesh.F(f, 2)).transpose(), &cot))
      continue;
    for (int c = 0; c < 3; ++c) {
      // Angle at corner c is opposite edge (i, j); contributes cot/2 to w_ij (Eq. 2.3).
      const Index i = mesh.F(f, (c + 1) % 3), j = mesh.F(f, (c + 2) % 3);
      const double w = 0.5 * cot[c];
      triplets.emplace_back(i, j, -w);
      triplets.emplace_back(j, i, -w);
      triplets.emplace_back(i, i, w);
      triplets.emplace_back(j, j, w);
    }
  }
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(triplets.begin(), triplets.end());
  return L;
}

Eigen::VectorXd barycentric_mass(const Mesh& mesh) {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(mesh.num_vertices());
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const double third = face_area(mesh, f) / 3.0;
    for (int c = 0; c < 3; ++c) m[mesh.F(f, c)] += third;
  }
  return m;
}

Eigen::VectorXd mean_curvature(const Mesh& mesh) {
  const Eigen::MatrixXd LV = cotan_laplacian(mesh) * Eigen::MatrixXd(mesh.V);
  const Eigen::VectorXd mass = barycentric_mass(mesh);
  Eigen::MatrixXd normals = Eigen::MatrixXd::Zero(mesh.V.rows(), 3);  // area-weighted
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a).transpose();
    for (int j = 0; j < 3; ++j) normals.row(mesh.F(f, j)) += n;
  }
  Eigen::VectorXd H(mesh.V.rows());
  for (Eigen::Index i = 0; i < H.size(); ++i) {
    const double len = normals.row(i).norm();
    H[i] = mass[i] > 0 && len > 0 ? 0.5 * LV.row(i).dot(normals.row(i)) / (len * mass[i])
                                  : std::numeric_limits<double>::quiet_NaN();
  }
  return H;
}

void check_laplacian_defined(const Mesh& mesh) {
  Index components = 0;
  const std::vector<Index> label = component_labels(mesh, &components);
  std::vector<char> stiff(static_cast<size_t>(components), 0);
  std::vector<Index> faces(static_cast<size_t>(components), 0);
  Eigen::Vector3d cot;
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Index c = label[mesh.F(f, 0)];
    ++faces[c];
    if (!stiff[c])
      stiff[c] = face_cotangents(mesh.V.row(mesh.F(f, 0)).transpose(),
                                 mesh.V.row(mesh.F(f, 1)).transpose(),
                                 mesh.V.row(mesh.F(f, 2)).transpose(), &cot);
  }
  for (Index c = 0; c < components; ++c)
    if (faces[c] > 0 && !stiff[c])
      throw InputError(
          (components > 1 ? "component " + std::to_string(c) + ": every one of its "
                          : std::string("every one of the ")) +
          std::to_string(faces[c]) +
          " faces is numerically degenerate (zero area, or a corner within about 1e-6 rad of 0 "
          "or 180 degrees), so its Laplacian is zero and it has no spectrum");
}

}  // namespace specsimp
