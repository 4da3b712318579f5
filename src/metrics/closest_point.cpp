/// @file closest_point.cpp
/// Closest-point projection matrix (fine surface -> coarse points) via CGAL's AABB tree.

#include <specsimp/errors.h>
#include <specsimp/projection.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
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

/// Below this many queries the TBB scheduling overhead is not worth it.
constexpr Eigen::Index kParallelGrain = 256;

/// One row of P: up to three (fine vertex, weight) pairs, weights summing to 1.
struct RowEntries {
  std::array<Index, 3> index{{0, 0, 0}};
  std::array<double, 3> weight{{0.0, 0.0, 0.0}};
  int count = 0;
};

/// Fills `row` with the single vertex of face `f` nearest to `q` (weight 1).
void nearest_vertex_row(const Mesh& fine, Index f, const Eigen::Vector3d& q, RowEntries& row) {
  Index best = fine.F(f, 0);
  double best_d2 = (fine.V.row(best).transpose() - q).squaredNorm();
  for (int k = 1; k < 3; ++k) {
    const Index v = fine.F(f, k);
    const double d2 = (fine.V.row(v).transpose() - q).squaredNorm();
    if (d2 < best_d2) {  // NaN distances never win, so `best` stays a valid index
      best = v;
      best_d2 = d2;
    }
  }
  row.index = {{best, 0, 0}};
  row.weight = {{1.0, 0.0, 0.0}};
  row.count = 1;
}

/// Barycentric coordinates of `q` (a point on, or numerically near, face `f`) written as
/// a sparse row: clamped to [0,1], tiny weights dropped, duplicate vertex indices merged,
/// renormalised so the weights sum to 1 (the largest absorbs the rounding remainder).
/// Degenerate (zero-area or needle) faces and non-finite results fall back to the
/// nearest vertex of the face.
RowEntries barycentric_row(const Mesh& fine, Index f, const Eigen::Vector3d& q) {
  RowEntries row;
  const Eigen::Vector3d a = fine.V.row(fine.F(f, 0)).transpose();
  const Eigen::Vector3d b = fine.V.row(fine.F(f, 1)).transpose();
  const Eigen::Vector3d c = fine.V.row(fine.F(f, 2)).transpose();
  const Eigen::Vector3d e0 = b - a;
  const Eigen::Vector3d e1 = c - a;
  const Eigen::Vector3d n = e0.cross(e1);
  const double n2 = n.squaredNorm();
  const double scale = e0.norm() * e1.norm();
  if (!(n2 > 0.0) || !(std::sqrt(n2) > kDegenerateSine * scale) || !q.allFinite()) {
    nearest_vertex_row(fine, f, q, row);
    return row;
  }

  // q - a = s e0 + t e1 (after projection along n): cross-product form, whose error
  // grows like 1/sin(angle) rather than 1/sin^2 for the normal-equation form.
  const Eigen::Vector3d d = q - a;
  const double s = d.cross(e1).dot(n) / n2;
  const double t = e0.cross(d).dot(n) / n2;
  std::array<double, 3> w{{1.0 - s - t, s, t}};
  if (!std::isfinite(w[0]) || !std::isfinite(w[1]) || !std::isfinite(w[2])) {
    nearest_vertex_row(fine, f, q, row);
    return row;
  }

  for (int k = 0; k < 3; ++k) {
    double wk = std::clamp(w[k], 0.0, 1.0);
    if (wk <= kWeightSnap) continue;
    const Index v = fine.F(f, k);
    int slot = 0;
    while (slot < row.count && row.index[slot] != v) ++slot;
    if (slot == row.count) {
      row.index[slot] = v;
      row.weight[slot] = 0.0;
      ++row.count;
    }
    row.weight[slot] += wk;
  }
  if (row.count == 0) {  // cannot happen for finite weights summing to 1; be safe
    nearest_vertex_row(fine, f, q, row);
    return row;
  }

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

/// Throws InputError unless the fine mesh has faces, valid face indices and finite
/// vertices, and every coarse point is finite.
void check_input(const Mesh& fine, const MatrixX3d& coarse_points) {
  if (fine.num_faces() == 0)
    throw InputError("closest_point_projection: the fine mesh has no faces");
  const Index nv = fine.num_vertices();
  for (Index f = 0; f < fine.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Index v = fine.F(f, k);
      if (v < 0 || v >= nv)
        throw InputError("closest_point_projection: fine face " + std::to_string(f) +
                         " references vertex " + std::to_string(v) + " (mesh has " +
                         std::to_string(nv) + " vertices)");
    }
  for (Index v = 0; v < nv; ++v)
    if (!fine.V.row(v).allFinite())
      throw InputError("closest_point_projection: fine vertex " + std::to_string(v) +
                       " has a non-finite coordinate");
  for (Eigen::Index i = 0; i < coarse_points.rows(); ++i)
    if (!coarse_points.row(i).allFinite())
      throw InputError("closest_point_projection: coarse point " + std::to_string(i) +
                       " has a non-finite coordinate");
}

}  // namespace

Eigen::SparseMatrix<double> closest_point_projection(const Mesh& fine,
                                                     const MatrixX3d& coarse_points) {
  check_input(fine, coarse_points);

  std::vector<Triangle> triangles;
  triangles.reserve(static_cast<std::size_t>(fine.num_faces()));
  auto point_of = [&fine](Index v) { return Point(fine.V(v, 0), fine.V(v, 1), fine.V(v, 2)); };
  for (Index f = 0; f < fine.num_faces(); ++f)
    triangles.emplace_back(point_of(fine.F(f, 0)), point_of(fine.F(f, 1)),
                           point_of(fine.F(f, 2)));

  // Build the tree and its distance-query accelerator eagerly: both are otherwise built
  // lazily on the first query, which must not race between worker threads.
  Tree tree(triangles.cbegin(), triangles.cend());
  tree.build();
  tree.accelerate_distance_queries();

  const Eigen::Index n = coarse_points.rows();
  std::vector<RowEntries> rows(static_cast<std::size_t>(n));
  auto query_range = [&](Eigen::Index begin, Eigen::Index end) {
    for (Eigen::Index i = begin; i < end; ++i) {
      const Point p(coarse_points(i, 0), coarse_points(i, 1), coarse_points(i, 2));
      const auto hit = tree.closest_point_and_primitive(p);
      const Index f = static_cast<Index>(hit.second - triangles.cbegin());
      const Eigen::Vector3d q(hit.first.x(), hit.first.y(), hit.first.z());
      rows[static_cast<std::size_t>(i)] = barycentric_row(fine, f, q);
    }
  };
  if (n < kParallelGrain) {
    query_range(0, n);
  } else {
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, kParallelGrain),
                      [&](const tbb::blocked_range<Eigen::Index>& r) {
                        query_range(r.begin(), r.end());
                      });
  }

  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(3 * n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const RowEntries& row = rows[static_cast<std::size_t>(i)];
    for (int k = 0; k < row.count; ++k)
      triplets.emplace_back(static_cast<int>(i), row.index[k], row.weight[k]);
  }
  Eigen::SparseMatrix<double> P(n, fine.num_vertices());
  P.setFromTriplets(triplets.begin(), triplets.end());
  P.makeCompressed();
  return P;
}

}  // namespace specsimp
