#include <specsimp/operators.h>

#include <algorithm>
#include <vector>

namespace specsimp {

double cotangent(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d u = b - a, v = c - a;
  const double cross = u.cross(v).norm();
  const double dot = u.dot(v);
  constexpr double kMax = 1e6;
  if (!(cross > 0)) return dot >= 0 ? kMax : -kMax;
  return std::clamp(dot / cross, -kMax, kMax);
}

Eigen::SparseMatrix<double> cotan_laplacian(const Mesh& mesh) {
  const Index n = mesh.num_vertices();
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(mesh.num_faces()) * 12);
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      // Angle at corner c is opposite edge (i, j); contributes cot/2 to w_ij (Eq. 2.3).
      const Index o = mesh.F(f, c), i = mesh.F(f, (c + 1) % 3), j = mesh.F(f, (c + 2) % 3);
      const double w = 0.5 * cotangent(mesh.V.row(o).transpose(), mesh.V.row(i).transpose(),
                                       mesh.V.row(j).transpose());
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

}  // namespace specsimp
