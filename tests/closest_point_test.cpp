// SPDX-License-Identifier: GPL-3.0-or-later
// Tests for closest_point_projection (src/metrics/closest_point.cpp) and the
// InputSurface it is built on (src/mesh/input_surface.cpp).
#include <specsimp/errors.h>
#include <specsimp/input_surface.h>
#include <specsimp/projection.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_meshes.h"

namespace specsimp {
namespace {

using SpMat = Eigen::SparseMatrix<double>;

/// Row i of P as a dense vector.
Eigen::VectorXd dense_row(const SpMat& P, Eigen::Index i) {
  return Eigen::VectorXd(P.row(i).transpose());
}

/// Number of stored entries of row i.
int row_nonzeros(const SpMat& P, Eigen::Index i) {
  int count = 0;
  for (Eigen::Index c = 0; c < P.outerSize(); ++c)
    for (SpMat::InnerIterator it(P, c); it; ++it)
      if (it.row() == i) ++count;
  return count;
}

/// Checks that row i of P is exactly one 1 in column j.
void expect_unit_row(const SpMat& P, Eigen::Index i, Eigen::Index j) {
  EXPECT_EQ(row_nonzeros(P, i), 1) << "row " << i;
  EXPECT_EQ(P.coeff(i, j), 1.0) << "row " << i;
}

MatrixX3d one_point(double x, double y, double z) {
  MatrixX3d p(1, 3);
  p << x, y, z;
  return p;
}

TEST(ClosestPoint, FineVerticesOfGridGiveIdentityRows) {
  const Mesh fine = test::grid(4, 3);
  const SpMat P = closest_point_projection(fine, fine.V);
  ASSERT_EQ(P.rows(), fine.num_vertices());
  ASSERT_EQ(P.cols(), fine.num_vertices());
  EXPECT_EQ(P.nonZeros(), fine.num_vertices());
  for (Index i = 0; i < fine.num_vertices(); ++i) expect_unit_row(P, i, i);
}

TEST(ClosestPoint, FineVerticesOfIcosphereGiveIdentityRows) {
  const Mesh fine = test::icosphere(2);
  const SpMat P = closest_point_projection(fine, fine.V);
  ASSERT_EQ(P.rows(), fine.num_vertices());
  for (Index i = 0; i < fine.num_vertices(); ++i) expect_unit_row(P, i, i);
}

TEST(ClosestPoint, PointAboveGridTriangleGivesBarycentricWeights) {
  // grid(2,2): vertex (i,j) has index 3j+i; cell (1,1) is split into faces (4,5,8) and
  // (4,8,7). Face (4,5,8) has corners (1,1), (2,1), (2,2). The point (1.6,1.3) in it:
  //   y - 1 = w8 = 0.3;  x - 1 = w5 + w8 -> w5 = 0.3;  w4 = 1 - 0.6 = 0.4.
  const Mesh fine = test::grid(2, 2);
  const MatrixX3d p = one_point(1.6, 1.3, 0.7);
  const SpMat P = closest_point_projection(fine, p);
  ASSERT_EQ(P.rows(), 1);
  ASSERT_EQ(P.cols(), 9);
  EXPECT_EQ(row_nonzeros(P, 0), 3);
  EXPECT_NEAR(P.coeff(0, 4), 0.4, 1e-14);
  EXPECT_NEAR(P.coeff(0, 5), 0.3, 1e-14);
  EXPECT_NEAR(P.coeff(0, 8), 0.3, 1e-14);
  EXPECT_NEAR(dense_row(P, 0).sum(), 1.0, 1e-15);

  const MatrixX3d q = P * fine.V;
  EXPECT_NEAR(q(0, 0), 1.6, 1e-14);
  EXPECT_NEAR(q(0, 1), 1.3, 1e-14);
  EXPECT_NEAR(q(0, 2), 0.0, 1e-14);
}

TEST(ClosestPoint, PointBelowOtherGridTriangle) {
  // Face (4,8,7) of grid(2,2): corners (1,1), (2,2), (1,2). Point (1.2,1.7) below it:
  //   x - 1 = w8 = 0.2;  y - 1 = w8 + w7 -> w7 = 0.5;  w4 = 0.3.
  const Mesh fine = test::grid(2, 2);
  const SpMat P = closest_point_projection(fine, one_point(1.2, 1.7, -2.0));
  EXPECT_EQ(row_nonzeros(P, 0), 3);
  EXPECT_NEAR(P.coeff(0, 4), 0.3, 1e-14);
  EXPECT_NEAR(P.coeff(0, 8), 0.2, 1e-14);
  EXPECT_NEAR(P.coeff(0, 7), 0.5, 1e-14);
}

TEST(ClosestPoint, PointsOffTheGridLandOnBoundaryEdgeOrCorner) {
  const Mesh fine = test::grid(2, 2);
  MatrixX3d p(2, 3);
  p << 0.25, -1.0, 0.5,  // closest point (0.25, 0, 0) on edge 0-1
      3.0, 3.0, 1.0;     // closest point is the corner (2,2) = vertex 8
  const SpMat P = closest_point_projection(fine, p);
  EXPECT_EQ(row_nonzeros(P, 0), 2);
  EXPECT_NEAR(P.coeff(0, 0), 0.75, 1e-14);
  EXPECT_NEAR(P.coeff(0, 1), 0.25, 1e-14);
  expect_unit_row(P, 1, 8);
}

TEST(ClosestPoint, ScaledIcosphereOntoCoarserIcosphere) {
  const Mesh fine = test::icosphere(2);       // 162 vertices
  const Mesh dense = test::icosphere(3);      // 642 vertices; the first 162 are fine's
  const MatrixX3d points = 1.1 * dense.V;
  const SpMat P = closest_point_projection(fine, points);
  ASSERT_EQ(P.rows(), dense.num_vertices());
  ASSERT_EQ(P.cols(), fine.num_vertices());

  const Eigen::VectorXd sums = P * Eigen::VectorXd::Ones(P.cols());
  for (Eigen::Index i = 0; i < sums.size(); ++i) EXPECT_NEAR(sums(i), 1.0, 1e-12) << i;
  for (Eigen::Index c = 0; c < P.outerSize(); ++c)
    for (SpMat::InnerIterator it(P, c); it; ++it) {
      EXPECT_GT(it.value(), 0.0);
      EXPECT_LE(it.value(), 1.0);
    }
  for (Eigen::Index i = 0; i < P.rows(); ++i) EXPECT_LE(row_nonzeros(P, i), 3) << i;

  // A vertex of the (convex, inscribed) fine mesh is the closest point to any point on
  // its outward ray, so those rows are unit rows.
  for (Index i = 0; i < fine.num_vertices(); ++i) expect_unit_row(P, i, i);

  // The reconstructed points lie on the fine surface: inside the unit sphere, outside
  // the inscribed sphere of the faces, and no farther from the query than any vertex.
  const MatrixX3d q = P * fine.V;
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    const double r = q.row(i).norm();
    EXPECT_LE(r, 1.0 + 1e-12);
    EXPECT_GT(r, 0.95);
    const double d = (q.row(i) - points.row(i)).norm();
    const double nearest_vertex = (fine.V.rowwise() - points.row(i)).rowwise().norm().minCoeff();
    EXPECT_LE(d, nearest_vertex + 1e-12);
  }
}

TEST(ClosestPoint, TetrahedronFaceCentre) {
  const Mesh fine = test::tetrahedron();
  // Centroid of face 0 = (0,1,2), pushed outwards along its normal.
  const Eigen::RowVector3d centre = (fine.V.row(0) + fine.V.row(1) + fine.V.row(2)) / 3.0;
  const Eigen::RowVector3d p = centre + 0.3 * centre.normalized();
  const SpMat P = closest_point_projection(fine, one_point(p(0), p(1), p(2)));
  EXPECT_EQ(row_nonzeros(P, 0), 3);
  for (Index v = 0; v < 3; ++v) EXPECT_NEAR(P.coeff(0, v), 1.0 / 3.0, 1e-14);
  EXPECT_EQ(P.coeff(0, 3), 0.0);
}

TEST(ClosestPoint, DegenerateFacesFallBackToNearestVertex) {
  // Only a zero-area (collinear) face and a face with a repeated index.
  Mesh fine;
  fine.V.resize(4, 3);
  fine.V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 5, 5, 5;
  fine.F.resize(2, 3);
  fine.F << 0, 1, 2, 3, 3, 3;
  MatrixX3d p(3, 3);
  p << 0.2, 1.0, 0.0,  // nearest face point (0.2,0,0): nearest vertex 0
      1.7, -1.0, 0.0,  // (1.7,0,0): vertex 2
      5, 5, 6;         // the point-like face: vertex 3 (merged to one entry)
  const SpMat P = closest_point_projection(fine, p);
  expect_unit_row(P, 0, 0);
  expect_unit_row(P, 1, 2);
  expect_unit_row(P, 2, 3);
}

TEST(ClosestPoint, EmptyCoarsePointSet) {
  const Mesh fine = test::grid(1, 1);
  const SpMat P = closest_point_projection(fine, MatrixX3d(0, 3));
  EXPECT_EQ(P.rows(), 0);
  EXPECT_EQ(P.cols(), 4);
}

TEST(ClosestPoint, BadInputThrows) {
  const Mesh fine = test::grid(2, 2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  Mesh no_faces;
  no_faces.V = fine.V;
  EXPECT_THROW(closest_point_projection(no_faces, fine.V), InputError);

  EXPECT_THROW(closest_point_projection(fine, one_point(0.5, nan, 0.0)), InputError);
  EXPECT_THROW(closest_point_projection(fine, one_point(inf, 0.5, 0.0)), InputError);

  Mesh bad_index = fine;
  bad_index.F(3, 1) = fine.num_vertices();
  EXPECT_THROW(closest_point_projection(bad_index, one_point(0.5, 0.5, 0.0)), InputError);
  bad_index.F(3, 1) = -1;
  EXPECT_THROW(closest_point_projection(bad_index, one_point(0.5, 0.5, 0.0)), InputError);

  Mesh bad_vertex = fine;
  bad_vertex.V(2, 0) = nan;
  EXPECT_THROW(closest_point_projection(bad_vertex, one_point(0.5, 0.5, 0.0)), InputError);
}

TEST(InputSurface, FacingIsTheCosineAgainstTheInterpolatedNormal) {
  const InputSurface plane(test::grid(2, 2));  // z = 0, normal +z
  const Eigen::Vector3d a(0.2, 0.2, 0.1), b(1.0, 0.2, 0.1), c(0.2, 1.0, 0.1);
  EXPECT_NEAR(plane.facing(a, b, c), 1.0, 1e-15);
  EXPECT_NEAR(plane.facing(a, c, b), -1.0, 1e-15);
  const Eigen::Vector3d tilted(0.2, 1.0, 0.9);  // 45 degrees about the x axis
  EXPECT_NEAR(plane.facing(a, b, tilted), std::sqrt(0.5), 1e-15);
  EXPECT_TRUE(std::isnan(plane.facing(a, b, 2.0 * b - a)));  // degenerate
  EXPECT_EQ(InputSurface(Mesh()).facing(a, c, b), 1.0);       // nothing to face
}

TEST(InputSurface, NearFaceHintDoesNotChangeTheClosestPoint) {
  const Mesh sphere = test::icosphere(2);
  const InputSurface surface(sphere);
  for (Index i = 0; i < sphere.num_vertices(); ++i) {
    const Eigen::Vector3d q = 1.2 * sphere.V.row(i).transpose() + Eigen::Vector3d(0.01, 0.02, 0.03);
    const Eigen::Vector3d expected = surface.normal_near(q);
    for (Index f : {Index(0), Index(i % sphere.num_faces())})
      EXPECT_LT((surface.normal_near(q, f) - expected).norm(), 1e-12 * expected.norm());
  }
}

/// A flat disk fanned around vertex 0: `valence` triangles share it.
Mesh fan_disk(int valence) {
  Mesh m;
  m.V.resize(valence + 1, 3);
  m.V.row(0) << 0, 0, 0;
  for (int i = 0; i < valence; ++i) {
    const double a = 2.0 * M_PI * i / valence;
    m.V.row(i + 1) << std::cos(a), std::sin(a), 0;
  }
  m.F.resize(valence, 3);
  for (int i = 0; i < valence; ++i) m.F.row(i) << 0, i + 1, (i + 1) % valence + 1;
  return m;
}

// Every triangle of the fan has the centre as its first corner, the point CGAL's
// distance accelerator would take for each of them: equal points it splits one at a time,
// which overflowed the stack from a valence of about 3 x 10^4.
TEST(InputSurface, FanOfOneHundredThousandTrianglesAroundOneVertex) {
  const Mesh fan = fan_disk(100000);
  const InputSurface surface(fan);
  const SurfacePoint centre = surface.closest(Eigen::Vector3d(0, 0, 0.5));
  ASSERT_EQ(centre.count, 1);
  EXPECT_EQ(centre.vertex[0], 0);
  // Points above the rim land on the rim's vertices; the projection of the fan onto its
  // own vertices is the identity.
  const SpMat P = closest_point_projection(fan, fan.V);
  for (Eigen::Index i :
       {Eigen::Index(0), Eigen::Index(1), Eigen::Index(50000), Eigen::Index(100000)})
    expect_unit_row(P, i, i);
}

}  // namespace
}  // namespace specsimp
