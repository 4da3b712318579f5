// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>
#include <specsimp/projection.h>
#include <specsimp/simplify.h>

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
  const SpectralEvaluation e = test::self_evaluation(bunny, 40);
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

TEST(Metrics, HeatKernelConservesHeatAndStartsAsADelta) {
  // Full dense eigenbasis of a tetrahedron: h_t sums (mass-weighted) to 1 at every t,
  // and at t = 0 it is the delta 1/m_ref at the reference vertex.
  const Mesh tet = test::tetrahedron();
  const Eigen::VectorXd m = barycentric_mass(tet);
  const EigenPairs all =
      dense_generalized_eigs(Eigen::MatrixXd(cotan_laplacian(tet)), m, /*vectors=*/true);
  for (double t : {0.0, 0.05, 1.0}) {
    const Eigen::VectorXd h = heat_kernel_signature(all.values, all.vectors, 2, t);
    EXPECT_NEAR(m.dot(h), 1.0, 1e-12) << t;
  }
  const Eigen::VectorXd h0 = heat_kernel_signature(all.values, all.vectors, 2, 0.0);
  for (Index x = 0; x < 4; ++x) EXPECT_NEAR(h0[x], x == 2 ? 1.0 / m[2] : 0.0, 1e-12);
  // Regular tetrahedron: the three other vertices are symmetric, and heat spreads to
  // the constant 1/area as t grows.
  const Eigen::VectorXd h = heat_kernel_signature(all.values, all.vectors, 2, 0.1);
  EXPECT_NEAR(h[0], h[1], 1e-12);
  EXPECT_NEAR(h[0], h[3], 1e-12);
  EXPECT_GT(h[2], h[0]);
  const Eigen::VectorXd hinf = heat_kernel_signature(all.values, all.vectors, 2, 1e3);
  EXPECT_NEAR(hinf[0], 1.0 / m.sum(), 1e-9);
  EXPECT_THROW(heat_kernel_signature(all.values, all.vectors, 4, 0.1), ParameterError);
  EXPECT_THROW(heat_kernel_signature(all.values, all.vectors, 0, -1.0), ParameterError);
}

TEST(Metrics, HeatKernelOfIdenticalMeshesIsIdentical) {
  const Mesh a = unit_area_copy(read_mesh(test::data_path("bunny.off")));
  const Mesh b = unit_area_copy(read_mesh(test::data_path("bunny.off")));
  const EigenPairs ea = generalized_eigs(cotan_laplacian(a), barycentric_mass(a), 30);
  const EigenPairs eb = generalized_eigs(cotan_laplacian(b), barycentric_mass(b), 30);
  EXPECT_EQ(heat_kernel_signature(ea.values, ea.vectors, 100, 0.01),
            heat_kernel_signature(eb.values, eb.vectors, 100, 0.01));
}

// The gap at the functional map's cut: a sphere's eigenvalues 1-3 are one triple, 4-8 a
// quintuple, so a cut after eigenvalue 2 (k = 2: the zero and the first of the triple)
// splits a repeated pair, and one after eigenvalue 4 (k = 4) falls between clusters.
TEST(Metrics, CutGapFlagsANearRepeatedPairAtTheCut) {
  const Mesh sphere = test::icosphere(3);
  const SpectralEvaluation split = test::self_evaluation(sphere, 2);
  ASSERT_EQ(split.k_used, 2);
  EXPECT_LT(split.cut_gap, 1e-3);
  EXPECT_TRUE(narrow_cut(split));
  const SpectralEvaluation between = test::self_evaluation(sphere, 4);
  const EigenPairs e = generalized_eigs(cotan_laplacian(unit_area_copy(sphere)),
                                        barycentric_mass(unit_area_copy(sphere)), 5);
  EXPECT_NEAR(between.cut_gap, (e.values[4] - e.values[3]) / e.values[4], 1e-8);
  EXPECT_GT(between.cut_gap, 0.3);  // l(l+1) for l = 1, 2: (6 - 2) / 6
  EXPECT_FALSE(narrow_cut(between));
  // Precomputed eigenpairs without one past the cut: unknown, never narrow.
  Eigen::SparseMatrix<double> I(sphere.num_vertices(), sphere.num_vertices());
  I.setIdentity();
  EvaluationOptions eo;
  eo.k_eval = 2;
  const EigenPairs two = generalized_eigs(cotan_laplacian(unit_area_copy(sphere)),
                                          barycentric_mass(unit_area_copy(sphere)), 2);
  const SpectralEvaluation unknown = evaluate_spectral(two.values, two.vectors, sphere, I, eo);
  EXPECT_TRUE(std::isnan(unknown.cut_gap));
  EXPECT_FALSE(narrow_cut(unknown));
}

TEST(Metrics, AProjectionOfOtherMeshesDoesNotFit) {
  const Mesh fine = specsimp::test::icosphere(3);
  SimplifyOptions o;
  o.target_vertices = 100;
  o.threads = 1;
  const SimplifyResult r = simplify(fine, o);
  EXPECT_NO_THROW(check_projection_fits(r.P, fine, r.mesh));  // exact: P V = V~
  EXPECT_NO_THROW(check_projection_fits(closest_point_projection(fine, r.mesh.V), fine, r.mesh));
  // The same sphere with its vertices numbered backwards: a mesh of the same size.
  Mesh reversed = fine;
  reversed.V = fine.V.colwise().reverse().eval();
  try {
    check_projection_fits(r.P, reversed, r.mesh);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not belong to these meshes"), std::string::npos)
        << e.what();
  }
  // Every coarse vertex a little off (2 % of the radius): still this mesh's P.
  Mesh moved = r.mesh;
  moved.V *= 1.02;
  EXPECT_NO_THROW(check_projection_fits(r.P, fine, moved));
}
