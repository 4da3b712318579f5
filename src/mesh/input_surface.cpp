// SPDX-License-Identifier: GPL-3.0-or-later
/// @file input_surface.cpp
/// Closest points and interpolated normals on a triangle mesh via CGAL's AABB tree.

#include <specsimp/input_surface.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace specsimp {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;

/// A face is treated as degenerate when |e0 x e1| <= kDegenerateSine * |e0| * |e1|,
/// i.e. when the sine of its angle at the first corner is below this (or an edge is 0).
constexpr double kDegenerateSine = 1e-12;

/// Barycentric weights at or below this are rounding noise (a point sitting on an edge
/// or a vertex) and are dropped before renormalising, keeping rows as sparse as the
/// geometry. The induced displacement is at most ~2e-13 of the face's size.
constexpr double kWeightSnap = 1e-13;

Eigen::Vector3d corner(const Mesh& mesh, Index f, int k) {
  return mesh.V.row(mesh.F(f, k)).transpose();
}

/// The single vertex of face `f` nearest to `q` (weight 1).
SurfacePoint nearest_vertex(const Mesh& mesh, Index f, const Eigen::Vector3d& q) {
  Index best = mesh.F(f, 0);
  double best_d2 = (mesh.V.row(best).transpose() - q).squaredNorm();
  for (int k = 1; k < 3; ++k) {
    const Index v = mesh.F(f, k);
    const double d2 = (mesh.V.row(v).transpose() - q).squaredNorm();
    if (d2 < best_d2) {  // NaN distances never win, so `best` stays a valid index
      best = v;
      best_d2 = d2;
    }
  }
  SurfacePoint row;
  row.face = f;
  row.vertex = {{best, 0, 0}};
  row.weight = {{1.0, 0.0, 0.0}};
  row.count = 1;
  return row;
}

/// Barycentric coordinates of `q` (a point on, or numerically near, face `f`) written as
/// a sparse row: clamped to [0,1], tiny weights dropped, duplicate vertex indices merged,
/// renormalised so the weights sum to 1 (the largest absorbs the rounding remainder).
/// Degenerate (zero-area or needle) faces and non-finite results fall back to the
/// nearest vertex of the face.
SurfacePoint barycentric(const Mesh& mesh, Index f, const Eigen::Vector3d& q) {
  const Eigen::Vector3d a = corner(mesh, f, 0);
  const Eigen::Vector3d e0 = corner(mesh, f, 1) - a;
  const Eigen::Vector3d e1 = corner(mesh, f, 2) - a;
  const Eigen::Vector3d n = e0.cross(e1);
  const double n2 = n.squaredNorm();
  const double scale = e0.norm() * e1.norm();
  if (!(n2 > 0.0) || !(std::sqrt(n2) > kDegenerateSine * scale) || !q.allFinite())
    return nearest_vertex(mesh, f, q);

  // q - a = s e0 + t e1 (after projection along n): cross-product form, whose error
  // grows like 1/sin(angle) rather than 1/sin^2 for the normal-equation form.
  const Eigen::Vector3d d = q - a;
  const double s = d.cross(e1).dot(n) / n2;
  const double t = e0.cross(d).dot(n) / n2;
  std::array<double, 3> w{{1.0 - s - t, s, t}};
  if (!std::isfinite(w[0]) || !std::isfinite(w[1]) || !std::isfinite(w[2]))
    return nearest_vertex(mesh, f, q);

  SurfacePoint row;
  row.face = f;
  for (int k = 0; k < 3; ++k) {
    const double wk = std::clamp(w[k], 0.0, 1.0);
    if (wk <= kWeightSnap) continue;
    const Index v = mesh.F(f, k);
    int slot = 0;
    while (slot < row.count && row.vertex[slot] != v) ++slot;
    if (slot == row.count) {
      row.vertex[slot] = v;
      row.weight[slot] = 0.0;
      ++row.count;
    }
    row.weight[slot] += wk;
  }
  if (row.count == 0)  // cannot happen for finite weights summing to 1; be safe
    return nearest_vertex(mesh, f, q);

  double sum = 0.0;
  for (int k = 0; k < row.count; ++k) sum += row.weight[k];
  int largest = 0;
  for (int k = 0; k < row.count; ++k) {
    row.weight[k] /= sum;
    if (row.weight[k] > row.weight[largest]) largest = k;
  }
  double others = 0.0;
  for (int k = 0; k < row.count; ++k)
    if (k != largest) others += row.weight[k];
  row.weight[largest] = 1.0 - others;
  return row;
}

/// The points CGAL's distance-query accelerator (a Kd-tree) starts a query from: every
/// distinct corner position once, with the first triangle that has it as its first
/// corner (CGAL's own choice of points), else the first that has it. CGAL's own set holds
/// each triangle's first corner: where many triangles share a corner its equal points,
/// which the Kd-tree's sliding-midpoint splitter separates one at a time, make its
/// recursion as deep as the valence (a stack overflow at high valence), and a fan of N
/// triangles around one vertex gives every query that vertex to start from: N boxes to
/// visit. The hint only starts
/// the search; the closest point is exact either way.
std::vector<Tree::Point_and_primitive_id> hint_points(const std::vector<Triangle>& triangles) {
  const std::size_t nf = triangles.size();
  std::vector<std::size_t> order(3 * nf);  // corner c of triangle f is entry c * nf + f
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto point = [&](std::size_t i) -> const Point& {
    return triangles[i % nf].vertex(static_cast<int>(i / nf));
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return point(a) < point(b); });
  order.erase(std::unique(order.begin(), order.end(),
                          [&](std::size_t a, std::size_t b) { return point(a) == point(b); }),
              order.end());
  std::sort(order.begin(), order.end());
  std::vector<Tree::Point_and_primitive_id> hints;
  hints.reserve(order.size());
  for (const std::size_t i : order)
    hints.emplace_back(point(i), triangles.cbegin() + static_cast<std::ptrdiff_t>(i % nf));
  return hints;
}

}  // namespace

struct InputSurface::Impl {
  Mesh mesh;
  std::vector<Triangle> triangles;  ///< the tree's primitives; never resized after build
  std::vector<Eigen::Vector3d> vertex_normal;
  Tree tree;
};

InputSurface::InputSurface(const Mesh& mesh) {
  auto impl = std::make_unique<Impl>();
  impl->mesh = mesh;
  const Index nv = mesh.num_vertices(), nf = mesh.num_faces();
  impl->vertex_normal.assign(static_cast<std::size_t>(nv), Eigen::Vector3d::Zero());
  impl->triangles.reserve(static_cast<std::size_t>(nf));
  auto point_of = [&mesh](Index v) { return Point(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)); };
  for (Index f = 0; f < nf; ++f) {
    impl->triangles.emplace_back(point_of(mesh.F(f, 0)), point_of(mesh.F(f, 1)),
                                 point_of(mesh.F(f, 2)));
    const Eigen::Vector3d a = corner(mesh, f, 0);
    const Eigen::Vector3d n = (corner(mesh, f, 1) - a).cross(corner(mesh, f, 2) - a);
    for (int c = 0; c < 3; ++c) impl->vertex_normal[mesh.F(f, c)] += n;
  }
  if (nf > 0) {
    // Build the tree and its distance-query accelerator eagerly: both are otherwise
    // built lazily on the first query, which must not race between threads.
    impl->tree.insert(impl->triangles.cbegin(), impl->triangles.cend());
    impl->tree.build();
    const std::vector<Tree::Point_and_primitive_id> hints = hint_points(impl->triangles);
    impl->tree.accelerate_distance_queries(hints.cbegin(), hints.cend());
  }
  impl_ = std::move(impl);
}

InputSurface::~InputSurface() = default;

bool InputSurface::empty() const { return impl_->triangles.empty(); }

SurfacePoint InputSurface::closest(const Eigen::Vector3d& q, Index near_face) const {
  const Point query(q.x(), q.y(), q.z());
  Tree::Point_and_primitive_id hit;
  if (near_face >= 0) {
    const auto hint = impl_->triangles.cbegin() + near_face;
    hit = impl_->tree.closest_point_and_primitive(
        query, {Kernel::Construct_projected_point_3()(*hint, query), hint});
  } else {
    hit = impl_->tree.closest_point_and_primitive(query);
  }
  const Index f = static_cast<Index>(hit.second - impl_->triangles.cbegin());
  return barycentric(impl_->mesh, f, Eigen::Vector3d(hit.first.x(), hit.first.y(), hit.first.z()));
}

Eigen::Vector3d InputSurface::normal_near(const Eigen::Vector3d& q, Index near_face) const {
  const SurfacePoint s = closest(q, near_face);
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (int k = 0; k < s.count; ++k) n += s.weight[k] * impl_->vertex_normal[s.vertex[k]];
  return n;
}

double InputSurface::facing(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c, Index near_face) const {
  if (empty()) return 1.0;
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const Eigen::Vector3d s = normal_near((a + b + c) / 3.0, near_face);
  const double d = n.norm() * s.norm();
  return d > 0 ? n.dot(s) / d : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace specsimp
