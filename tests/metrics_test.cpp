#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/metrics.h>

#include <gtest/gtest.h>

#include "test_meshes.h"

using namespace specsimp;

TEST(Metrics, LevdHandComputed) {
  Eigen::VectorXd a(3), b(3);
  a << 0, 4, 9;
  b << 0, 1, 16;
  // terms: 0; (2-1)^2/(2+1) = 1/3; (3-4)^2/(3+4) = 1/7
  EXPECT_NEAR(levd(a, b), 0.5 * (1.0 / 3 + 1.0 / 7), 1e-15);
  EXPECT_EQ(levd(a, a), 0.0);
  EXPECT_NEAR(levd(a, b), levd(b, a), 1e-15);
}

TEST(Metrics, RelativeErrorSkipsZeroEigenvalues) {
  Eigen::VectorXd a(4), b(4);
  a << 0, 2, 4, 10;
  b << 1e-12, 3, 2, 10;
  EXPECT_NEAR(mean_relative_error(a, b, 4), (0.5 + 0.5 + 0.0) / 3, 1e-15);
  EXPECT_NEAR(mean_relative_error(a, b, 2), 0.5, 1e-15);
}

TEST(Metrics, FunctionalMapNormsHandComputed) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd l(2), lt(2);
  l << 1, 2;
  lt << 1, 3;
  EXPECT_NEAR(commutativity_norm(C, l, l), 0.0, 1e-15);
  EXPECT_NEAR(commutativity_norm(C, l, lt), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(orthonormality_norm(C), 0.0, 1e-15);
  C(1, 1) = -1;  // sign flips are fine
  EXPECT_NEAR(orthonormality_norm(C), 0.0, 1e-15);
  C = 2 * Eigen::MatrixXd::Identity(2, 2);
  EXPECT_NEAR(orthonormality_norm(C), 3 * std::sqrt(2.0), 1e-14);
  // Off-diagonal C: C Lambda - Lambda~ C = [[0, 2-1], ...]
  C << 0, 1, 1, 0;
  EXPECT_NEAR(commutativity_norm(C, l, l), std::sqrt((1.0 + 1.0) / 2.0), 1e-15);
}

TEST(Metrics, MeshAgainstItselfWithIdentity) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  Eigen::SparseMatrix<double> I(bunny.num_vertices(), bunny.num_vertices());
  I.setIdentity();
  EvaluationOptions o;
  o.k_eval = 40;
  const SpectralEvaluation e = evaluate_spectral(bunny, bunny, I, o);
  EXPECT_EQ(e.k_used, 40);
  EXPECT_LT(e.CD, 1e-8);
  EXPECT_LT(e.CL, 1e-6);
  EXPECT_LT(e.levd15, 1e-12);
  EXPECT_LT(e.eig_rel_err_15, 1e-12);
}

TEST(Metrics, UnitAreaNormalisation) {
  Mesh s = test::icosphere(2, 3.0);
  const Mesh u = unit_area_copy(s);
  EXPECT_NEAR(surface_area(u), 1.0, 1e-12);
}

TEST(Metrics, ScaleInvariant) {
  // The metrics use unit-area copies: scaling a mesh changes nothing.
  const Mesh a = test::icosphere(3, 1.0);
  Mesh b = a;
  b.V *= 7.5;
  Eigen::SparseMatrix<double> I(a.num_vertices(), a.num_vertices());
  I.setIdentity();
  EvaluationOptions o;
  o.k_eval = 20;
  const SpectralEvaluation e = evaluate_spectral(a, b, I, o);
  EXPECT_LT(e.levd15, 1e-10) << e.fine_values.head(15).transpose() << "\n" << e.coarse_values.head(15).transpose();
  EXPECT_LT(e.eig_rel_err_100, 1e-8);
}

TEST(Metrics, SizeMismatchIsInputError) {
  const Mesh a = test::icosphere(2);
  Eigen::SparseMatrix<double> P(3, 3);
  EXPECT_THROW(evaluate_spectral(a, a, P), InputError);
}
