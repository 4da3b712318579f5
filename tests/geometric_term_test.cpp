// SPDX-License-Identifier: GPL-3.0-or-later
// The fast engine's geometric term (SimplifyOptions::geometric_weight): the vertex
// quadrics themselves, and what the term does to an output.
#include <specsimp/errors.h>
#include <specsimp/input_surface.h>
#include <specsimp/io.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>

#include <limits>

#include "../src/simplify/quadrics.h"
#include "test_meshes.h"

using namespace specsimp;
using specsimp::detail::QuadricField;

namespace {

Eigen::Vector3d position(const Mesh& m, Index v) { return m.V.row(v).transpose(); }

/// Mean squared distance from the output's vertices to the input surface.
double mean_squared_distance(const Mesh& input, const Mesh& output) {
  const InputSurface surface(input);
  double sum = 0.0;
  for (Index v = 0; v < output.num_vertices(); ++v) {
    const Eigen::Vector3d q = position(output, v);
    const SurfacePoint s = surface.closest(q);
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int i = 0; i < s.count; ++i) p += s.weight[i] * position(input, s.vertex[i]);
    sum += (q - p).squaredNorm();
  }
  return sum / output.num_vertices();
}

}  // namespace

TEST(Quadrics, FlatGridMeasuresAreaTimesSquaredHeight) {
  const Mesh m = test::grid(4, 4);  // unit squares, z = 0
  const QuadricField q(m, 1.0);
  const Index center = 2 * 5 + 2;  // interior: six faces of area 1/2 around it
  const Eigen::Vector3d p = position(m, center);
  EXPECT_NEAR(q.error(center, center, p), 0.0, 1e-12);
  const Eigen::Vector3d up = p + Eigen::Vector3d(0.3, -0.2, 0.5);
  // Both "ends" are the centre: its quadric counted twice, 2 * 3 * 0.5^2.
  EXPECT_NEAR(q.error(center, center, up), 2 * 3.0 * 0.25, 1e-12);
  // In the plane, away from the boundary: no error.
  EXPECT_NEAR(q.error(center, center + 1, p + Eigen::Vector3d(0.5, 0.5, 0)), 0.0, 1e-12);
}

TEST(Quadrics, BoundaryPlanesKeepTheOutline) {
  const Mesh m = test::grid(4, 4);
  const QuadricField q(m, 1.0);
  const Index edge_vertex = 2;  // on the boundary y = 0, between (1,0) and (3,0)
  const Eigen::Vector3d p = position(m, edge_vertex);
  EXPECT_NEAR(q.error(edge_vertex, edge_vertex, p), 0.0, 1e-12);
  // Along the boundary line: still on every plane.
  EXPECT_NEAR(q.error(edge_vertex, edge_vertex, p + Eigen::Vector3d(0.4, 0, 0)), 0.0, 1e-12);
  // Off the outline, in the mesh's plane: the boundary planes see it.
  EXPECT_GT(q.error(edge_vertex, edge_vertex, p + Eigen::Vector3d(0, 0.4, 0)), 0.1);
}

TEST(Quadrics, ClosedSurfaceVerticesLieOnTheirPlanes) {
  const Mesh m = test::icosphere(2);
  const QuadricField q(m, 1.0);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    EXPECT_NEAR(q.error(v, v, position(m, v)), 0.0, 1e-12);
    EXPECT_GT(q.error(v, v, 1.1 * position(m, v)), 0.0);
  }
}

TEST(GeometricTerm, KeepsTheOutputCloserToTheInputSurface) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  SimplifyOptions o;
  o.target_vertices = 400;
  o.fast.geometric_weight = 0.0;
  const SimplifyResult spectral = simplify(bunny, o);
  o.fast.geometric_weight = 1e4;
  const SimplifyResult shaped = simplify(bunny, o);
  ASSERT_TRUE(spectral.reached_target && shaped.reached_target);
  // Measured 0.27 of the spectral cost's mean squared distance (bunny -> 400).
  EXPECT_LT(mean_squared_distance(bunny, shaped.mesh),
            0.5 * mean_squared_distance(bunny, spectral.mesh));
}

TEST(GeometricTerm, RefusesBadWeights) {
  const Mesh m = test::icosphere(2);
  SimplifyOptions o;
  o.target_vertices = 100;
  for (double w : {-0.5, -2.0, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    o.fast.geometric_weight = w;
    EXPECT_THROW(simplify(m, o), ParameterError) << w;
  }
}

TEST(GeometricTerm, ResolvedByThePlan) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  SimplifyOptions o;
  o.target_vertices = 600;
  EXPECT_EQ(plan_simplify(bunny, o).geometric_weight, 30.0);  // one partition
  o.partitions = 4;
  EXPECT_EQ(plan_simplify(bunny, o).geometric_weight, 300.0);  // partitioned
  o.fast.geometric_weight = 0.0;
  EXPECT_EQ(plan_simplify(bunny, o).geometric_weight, 0.0);
  o.fast.geometric_weight = 7.5;
  o.partitions.reset();  // automatic
  EXPECT_EQ(plan_simplify(bunny, o).geometric_weight, 7.5);
  o.method = SimplifyMethod::Qem;
  EXPECT_EQ(plan_simplify(bunny, o).geometric_weight, 0.0);  // not the fast engine
}

/// The merged quadric's minimum: on a sphere, an edge's two vertices' planes meet
/// outside the sphere, near the edge's midpoint pushed out toward the surface; on a flat
/// grid the planes do not pin a point (a plane of minima) and there is none.
TEST(Quadrics, OptimumOfAnEdge) {
  const Mesh sphere = test::icosphere(2);
  const QuadricField q(sphere, 1.0);
  const Index u = sphere.F(0, 0), v = sphere.F(0, 1);
  const Eigen::Vector3d pu = position(sphere, u), pv = position(sphere, v);
  Eigen::Vector3d p;
  ASSERT_TRUE(q.optimum(u, v, pu, pv, p));
  const Eigen::Vector3d mid = 0.5 * (pu + pv);
  EXPECT_GT(p.norm(), mid.norm());  // outside the chord, toward the surface
  EXPECT_LE((p - mid).norm(), 0.5 * (pv - pu).norm());
  for (const double a : {0.0, 0.5, 1.0})  // no worse than any point of the edge
    EXPECT_LE(q.error(u, v, p), q.error(u, v, (1 - a) * pu + a * pv) + 1e-15);
  const Mesh flat = test::grid(4, 4);
  const QuadricField qf(flat, 1.0);
  const Index c = 2 * 5 + 2;
  EXPECT_FALSE(qf.optimum(c, c + 1, position(flat, c), position(flat, c + 1), p));
}
