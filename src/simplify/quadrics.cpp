// SPDX-License-Identifier: GPL-3.0-or-later
#include "quadrics.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "../mesh/topology.h"

namespace specsimp::detail {

Quadric Quadric::plane(const Eigen::Vector3d& n, double d, double weight) {
  Quadric r;
  const double a = n.x(), b = n.y(), c = n.z();
  r.q = {a * a, a * b, a * c, a * d, b * b, b * c, b * d, c * c, c * d, d * d};
  for (double& x : r.q) x *= weight;
  return r;
}

QuadricField::QuadricField(const Mesh& input, double weight) {
  q_.assign(static_cast<size_t>(input.num_vertices()), Quadric{});
  auto point = [&](Index v) -> Eigen::Vector3d { return input.V.row(v).transpose(); };
  auto corner = [&](Index f, int c) { return point(input.F(f, c)); };
  // Twice the face's area times its unit normal.
  auto face_cross = [&](Index f) -> Eigen::Vector3d {
    return (corner(f, 1) - corner(f, 0)).cross(corner(f, 2) - corner(f, 0));
  };
  for (Index f = 0; f < input.num_faces(); ++f) {
    const Eigen::Vector3d cross = face_cross(f);
    const double twice_area = cross.norm();
    if (!(twice_area > 0.0)) continue;  // a degenerate face has no plane
    const Eigen::Vector3d n = cross / twice_area;
    area_ += 0.5 * twice_area;
    const Quadric face = Quadric::plane(n, -n.dot(corner(f, 0)), 0.5 * twice_area);
    for (int c = 0; c < 3; ++c) q_[input.F(f, c)] += face;
  }
  // A side of face f that no other face shares is on the boundary; the faces around the
  // end with fewer of them are searched (a high-valence vertex costs no more). Its plane
  // is added in the order of the edges' keys.
  const VertexFaces around = vertex_faces(input);
  std::vector<std::pair<uint64_t, Index>> boundary;  // (edge_key, its face)
  for (Index f = 0; f < input.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Index a = input.F(f, c), b = input.F(f, (c + 1) % 3);
      const Index end = around.size(a) <= around.size(b) ? a : b, other = end == a ? b : a;
      const bool shared = std::any_of(around.begin(end), around.end(end), [&](Index g) {
        return g != f &&
               (input.F(g, 0) == other || input.F(g, 1) == other || input.F(g, 2) == other);
      });
      if (!shared) boundary.emplace_back(edge_key(a, b), f);
    }
  std::sort(boundary.begin(), boundary.end());
  for (const auto& [key, f] : boundary) {
    const Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xffffffffu);
    Eigen::Vector3d m = (point(b) - point(a)).cross(face_cross(f));
    const double len = m.norm();
    if (!(len > 0.0)) continue;
    m /= len;
    const Quadric side =
        Quadric::plane(m, -m.dot(point(a)), kBoundaryWeight * (point(b) - point(a)).squaredNorm());
    q_[a] += side;
    q_[b] += side;
  }
  set_weight(weight);
}

bool QuadricField::optimum(Index u, Index v, const Eigen::Vector3d& pu, const Eigen::Vector3d& pv,
                           Eigen::Vector3d& p) const {
  Quadric s = q_[u];
  s += q_[v];
  const auto& q = s.q;
  Eigen::Matrix3d A;
  A << q[0], q[1], q[2], q[1], q[4], q[5], q[2], q[5], q[7];
  const Eigen::Vector3d b(q[3], q[6], q[8]);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
  if (es.info() != Eigen::Success) return false;
  const Eigen::Vector3d ev = es.eigenvalues();
  if (!(ev[0] > 1e-6 * ev[2]) || !(ev[2] > 0)) return false;  // a plane or a line of minima
  p = -es.eigenvectors() * (es.eigenvectors().transpose() * b).cwiseQuotient(ev);
  const Eigen::Vector3d mid = 0.5 * (pu + pv);
  return p.allFinite() && (p - mid).norm() <= 0.5 * (pv - pu).norm();
}

}  // namespace specsimp::detail
