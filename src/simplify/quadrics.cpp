#include "quadrics.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "../mesh/topology.h"

namespace specsimp::detail {

Quadric Quadric::plane(const Eigen::Vector3d& n, double d, double weight) {
  Quadric r;
  const double a = n.x(), b = n.y(), c = n.z();
  r.q = {a * a, a * b, a * c, a * d, b * b, b * c, b * d, c * c, c * d, d * d};
  for (double& x : r.q) x *= weight;
  return r;
}

QuadricField::QuadricField(const Mesh& input) {
  q_.assign(static_cast<size_t>(input.num_vertices()), Quadric{});
  // Directed edges (a, b, face), sorted by the undirected edge: an edge met once is on
  // the boundary.
  std::vector<std::pair<uint64_t, Index>> sides;
  sides.reserve(static_cast<size_t>(3 * input.num_faces()));
  for (Index f = 0; f < input.num_faces(); ++f) {
    const Eigen::Vector3d p0 = input.V.row(input.F(f, 0)).transpose();
    const Eigen::Vector3d p1 = input.V.row(input.F(f, 1)).transpose();
    const Eigen::Vector3d p2 = input.V.row(input.F(f, 2)).transpose();
    const Eigen::Vector3d cross = (p1 - p0).cross(p2 - p0);
    const double twice_area = cross.norm();
    for (int c = 0; c < 3; ++c)
      sides.emplace_back(edge_key(input.F(f, c), input.F(f, (c + 1) % 3)), f);
    if (!(twice_area > 0.0)) continue;  // a degenerate face has no plane
    const Eigen::Vector3d n = cross / twice_area;
    area_ += 0.5 * twice_area;
    const Quadric face = Quadric::plane(n, -n.dot(p0), 0.5 * twice_area);
    for (int c = 0; c < 3; ++c) q_[input.F(f, c)] += face;
  }
  std::sort(sides.begin(), sides.end());
  for (size_t i = 0; i < sides.size();) {
    size_t j = i + 1;
    while (j < sides.size() && sides[j].first == sides[i].first) ++j;
    if (j == i + 1) {
      const Index f = sides[i].second;
      const Index a = static_cast<Index>(sides[i].first >> 32),
                  b = static_cast<Index>(sides[i].first & 0xffffffffu);
      const Eigen::Vector3d pa = input.V.row(a).transpose(), pb = input.V.row(b).transpose();
      const Eigen::Vector3d p0 = input.V.row(input.F(f, 0)).transpose();
      const Eigen::Vector3d fn = (input.V.row(input.F(f, 1)).transpose() - p0)
                                     .cross(input.V.row(input.F(f, 2)).transpose() - p0);
      Eigen::Vector3d m = (pb - pa).cross(fn);
      const double len = m.norm();
      if (len > 0.0) {
        m /= len;
        const Quadric side =
            Quadric::plane(m, -m.dot(pa), kBoundaryWeight * (pb - pa).squaredNorm());
        q_[a] += side;
        q_[b] += side;
      }
    }
    i = j;
  }
}

void QuadricField::set_weight(double weight) {
  scale_ = area_ > 0.0 ? weight / std::pow(area_, 2.5) : 0.0;
}

}  // namespace specsimp::detail
