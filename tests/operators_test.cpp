// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/io.h>
#include <specsimp/operators.h>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "test_meshes.h"

using namespace specsimp;

namespace {

void expect_laplacian_properties(const Mesh& mesh) {
  const Eigen::SparseMatrix<double> L = cotan_laplacian(mesh);
  ASSERT_EQ(L.rows(), mesh.num_vertices());
  // L * 1 = 0
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(L.cols());
  EXPECT_LT((L * ones).cwiseAbs().maxCoeff(), 1e-10 * L.diagonal().cwiseAbs().maxCoeff());
  // symmetric
  const Eigen::SparseMatrix<double> Lt = L.transpose();
  EXPECT_LT((L - Lt).norm(), 1e-12 * L.norm());
  // positive semi-definite (dense check on small meshes)
  if (L.rows() <= 1000) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(L), Eigen::EigenvaluesOnly);
    EXPECT_GT(es.eigenvalues().minCoeff(), -1e-9 * es.eigenvalues().maxCoeff());
  }
  // sum of M = area
  EXPECT_NEAR(barycentric_mass(mesh).sum(), surface_area(mesh), 1e-12 * surface_area(mesh));
}

}  // namespace

TEST(Operators, LaplacianPropertiesIcosphere) { expect_laplacian_properties(test::icosphere(3)); }
TEST(Operators, LaplacianPropertiesGridWithBoundary) { expect_laplacian_properties(test::grid(6, 4)); }
TEST(Operators, LaplacianPropertiesBunny) {
  expect_laplacian_properties(read_mesh(test::data_path("bunny.off")));
}
TEST(Operators, LaplacianPropertiesTorus) {
  expect_laplacian_properties(read_mesh(test::data_path("tiny_torus.obj")));
}

TEST(Operators, BoundaryEdgeHasOneAngle) {
  // Unit square split along the diagonal (0,0)-(1,1): right angles opposite the
  // diagonal, 45 degrees opposite each boundary edge.
  const Mesh m = test::grid(1, 1);  // vertices 0=(0,0) 1=(1,0) 2=(0,1) 3=(1,1)
  const Eigen::SparseMatrix<double> L = cotan_laplacian(m);
  EXPECT_NEAR(L.coeff(0, 1), -0.5, 1e-14);  // boundary edge: cot 45 / 2
  EXPECT_NEAR(L.coeff(0, 3), 0.0, 1e-14);   // diagonal: cot 90 + cot 90
  EXPECT_NEAR(L.coeff(1, 3), -0.5, 1e-14);
  EXPECT_NEAR(L.coeff(0, 0), 1.0, 1e-14);
}

TEST(Operators, MassIsOneThirdOfIncidentArea) {
  const Mesh m = test::vertex_onering(6);
  const Eigen::VectorXd M = barycentric_mass(m);
  const double tri = 0.5 * std::sin(M_PI / 3.0);
  EXPECT_NEAR(M[0], 6 * tri / 3.0, 1e-14);
  EXPECT_NEAR(M[1], 2 * tri / 3.0, 1e-14);
}

TEST(Operators, EquilateralCotangentWeights) {
  // Regular hexagon fan: every interior spoke has two 60 degree angles: w = cot60.
  const Mesh m = test::vertex_onering(6);
  const Eigen::SparseMatrix<double> L = cotan_laplacian(m);
  EXPECT_NEAR(L.coeff(0, 1), -1.0 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(L.coeff(1, 2), -0.5 / std::sqrt(3.0), 1e-12);  // rim edge: one angle
}

TEST(Operators, MeanCurvatureOfASphereIsOneOverItsRadius) {
  // On average over the area 1/r (barycentric mass is off by up to 15 % at an
  // icosphere's valence-5 vertices), and exactly 1/length under scaling.
  const Mesh unit = test::icosphere(4, 1.0);
  const Eigen::VectorXd H1 = mean_curvature(unit);
  const Eigen::VectorXd m = barycentric_mass(unit);
  EXPECT_NEAR(m.dot(H1) / m.sum(), 1.0, 0.01);
  EXPECT_GT(H1.minCoeff(), 0.9);
  EXPECT_LT(H1.maxCoeff(), 1.2);
  Mesh big = unit;
  big.V *= 2.5;
  EXPECT_LT((mean_curvature(big) - H1 / 2.5).cwiseAbs().maxCoeff(), 1e-12);
  // Reversed faces (inward normals) flip the sign.
  Mesh inward = unit;
  inward.F.col(1).swap(inward.F.col(2));
  EXPECT_LT((mean_curvature(inward) + H1).cwiseAbs().maxCoeff(), 1e-12);
  // A flat grid: zero inside.
  const Eigen::VectorXd Hg = mean_curvature(test::grid(6, 6));
  EXPECT_NEAR(Hg[3 * 7 + 3], 0.0, 1e-12);
}
