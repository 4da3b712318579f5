// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/operators.h>

#include <gtest/gtest.h>

#include "test_meshes.h"

using namespace specsimp;

namespace {

Mesh two_spheres() {
  return test::side_by_side(test::icosphere(2, 1.0), test::icosphere(1, 0.5),
                            Eigen::RowVector3d(3, 0, 0));
}

}  // namespace

TEST(Eigen, FineSphereMatchesSphericalHarmonics) {
  const Mesh sphere = test::icosphere(4, 1.0);
  ASSERT_GE(sphere.num_vertices(), 2562);
  const EigenPairs e = generalized_eigs(cotan_laplacian(sphere), barycentric_mass(sphere), 16);
  ASSERT_EQ(e.values.size(), 16);
  EXPECT_LT(std::abs(e.values[0]), 1e-8);
  // l = 1, 2, 3 with multiplicities 3, 5, 7: eigenvalue l(l+1).
  int i = 1;
  for (int l = 1; l <= 3; ++l)
    for (int m = 0; m < 2 * l + 1; ++m, ++i) {
      const double expected = l * (l + 1);
      EXPECT_NEAR(e.values[i], expected, 0.02 * expected) << "index " << i << " l=" << l;
    }
  // multiplicity gaps: a clear jump between the groups
  EXPECT_GT(e.values[4] - e.values[3], 1.0);
  EXPECT_GT(e.values[9] - e.values[8], 1.0);
}

TEST(Eigen, SparseAgreesWithDense) {
  for (const Mesh& mesh : {test::icosphere(2), test::grid(12, 9),
                           read_mesh(test::data_path("tiny_torus.obj"))}) {
    const auto L = cotan_laplacian(mesh);
    const auto M = barycentric_mass(mesh);
    const int k = 10;
    EigenSolverOptions sparse;
    sparse.dense_max_size = 0;
    const EigenPairs s = generalized_eigs(L, M, k, sparse);
    EXPECT_EQ(s.sparse_blocks, 1);
    const EigenPairs d = dense_generalized_eigs(Eigen::MatrixXd(L), M);
    for (int i = 0; i < k; ++i)
      EXPECT_NEAR(s.values[i], d.values[i], 1e-8 * std::max(1.0, std::abs(d.values[i])));
    // M-orthonormal eigenvectors satisfying L v = lambda M v
    const Eigen::MatrixXd G = s.vectors.transpose() * M.asDiagonal() * s.vectors;
    EXPECT_LT((G - Eigen::MatrixXd::Identity(k, k)).norm(), 1e-8);
    const Eigen::MatrixXd R = L * s.vectors - M.asDiagonal() * s.vectors * s.values.asDiagonal();
    EXPECT_LT(R.norm(), 1e-6 * std::max(1.0, s.values.maxCoeff()));
  }
}

TEST(Eigen, SeveralComponentsGiveRepeatedZero) {
  const Mesh m = two_spheres();
  EigenSolverOptions sparse;
  sparse.dense_max_size = 0;
  const auto L = cotan_laplacian(m);
  const auto M = barycentric_mass(m);
  const EigenPairs e = generalized_eigs(L, M, 8, sparse);
  EXPECT_LT(std::abs(e.values[0]), 1e-8);
  EXPECT_LT(std::abs(e.values[1]), 1e-8);
  EXPECT_GT(e.values[2], 0.1);
  const EigenPairs d = dense_generalized_eigs(Eigen::MatrixXd(L), M);
  for (int i = 0; i < 8; ++i)
    EXPECT_NEAR(e.values[i], d.values[i], 1e-8 * std::max(1.0, d.values[i]));
}

TEST(Eigen, TooFewVerticesIsAClearError) {
  const Mesh t = test::tetrahedron();
  EXPECT_THROW(generalized_eigs(cotan_laplacian(t), barycentric_mass(t), 4), ParameterError);
  EXPECT_THROW(generalized_eigs(cotan_laplacian(t), barycentric_mass(t), 0), ParameterError);
  EXPECT_NO_THROW(generalized_eigs(cotan_laplacian(t), barycentric_mass(t), 3));
}

TEST(Eigen, ZeroMassIsRefused) {
  const Mesh s = test::icosphere(1);
  Eigen::VectorXd M = barycentric_mass(s);
  M[3] = 0.0;
  EXPECT_THROW(generalized_eigs(cotan_laplacian(s), M, 5), NumericalError);
}
