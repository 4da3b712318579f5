// SPDX-License-Identifier: GPL-3.0-or-later
/// @file closest_point.cpp
/// Closest-point projection matrix (fine surface -> coarse points) via InputSurface.

#include <specsimp/errors.h>
#include <specsimp/input_surface.h>
#include <specsimp/projection.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstddef>
#include <string>
#include <vector>

namespace specsimp {

namespace {

/// Below this many queries the TBB scheduling overhead is not worth it.
constexpr Eigen::Index kParallelGrain = 256;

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

  const InputSurface surface(fine);
  const Eigen::Index n = coarse_points.rows();
  std::vector<SurfacePoint> rows(static_cast<std::size_t>(n));
  auto query_range = [&](Eigen::Index begin, Eigen::Index end) {
    for (Eigen::Index i = begin; i < end; ++i)
      rows[static_cast<std::size_t>(i)] = surface.closest(coarse_points.row(i).transpose());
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
    const SurfacePoint& row = rows[static_cast<std::size_t>(i)];
    for (int k = 0; k < row.count; ++k)
      triplets.emplace_back(static_cast<int>(i), row.vertex[k], row.weight[k]);
  }
  Eigen::SparseMatrix<double> P(n, fine.num_vertices());
  P.setFromTriplets(triplets.begin(), triplets.end());
  P.makeCompressed();
  return P;
}

Eigen::SparseMatrix<double> prolongation(const Mesh& coarse, const Mesh& fine) {
  return closest_point_projection(coarse, fine.V);
}

}  // namespace specsimp
