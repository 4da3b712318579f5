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
  EXPECT_LT(e.levd, 1e-12);
  EXPECT_LT(e.eig_rel_err_first, 1e-12);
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
  EXPECT_LT(e.levd, 1e-10) << e.fine_values.head(15).transpose() << "\n" << e.coarse_values.head(15).transpose();
  EXPECT_LT(e.eig_rel_err_all, 1e-8);
  ASSERT_EQ(e.hks_diag_err.size(), 3u);
  for (const HksDiagonalError& h : e.hks_diag_err) EXPECT_LT(h.err, 1e-6) << h.t;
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

// ---- the diagonal heat kernel signature and its error (SpectralEvaluation::hks_diag_err)

TEST(Metrics, DiagonalHeatKernelSignatureIsTheKernelsDiagonalAndIntegratesToTheHeatTrace) {
  // Any M-orthonormal eigenpairs: sum_x m_x phi_i(x)^2 = 1, so sum_x m_x h_t(x) =
  // sum_i exp(-lambda_i t), the heat trace of the pairs used.
  const Mesh bunny = unit_area_copy(read_mesh(test::data_path("bunny.off")));
  const Eigen::VectorXd m = barycentric_mass(bunny);
  const EigenPairs e = generalized_eigs(cotan_laplacian(bunny), m, 30);
  for (double t : {0.0, 0.001, 0.01, 0.1}) {
    const Eigen::VectorXd h = diagonal_heat_kernel_signature(e.values, e.vectors, t);
    ASSERT_EQ(h.size(), bunny.num_vertices());
    EXPECT_NEAR(m.dot(h), (-t * e.values.array()).exp().sum(), 1e-9) << t;
    for (Index x : {0, 100, 2000})  // h_t(x) = k_t(x, x)
      EXPECT_NEAR(h[x], heat_kernel_signature(e.values, e.vectors, x, t)[x], 1e-12 * h[x]);
    EXPECT_GE(h.minCoeff(), 0.0);
  }
  // The full basis of a tetrahedron: at t = 0, sum_i phi_i(x)^2 = 1 / m_x.
  const Mesh tet = test::tetrahedron();
  const Eigen::VectorXd mt = barycentric_mass(tet);
  const EigenPairs all =
      dense_generalized_eigs(Eigen::MatrixXd(cotan_laplacian(tet)), mt, /*vectors=*/true);
  const Eigen::VectorXd h0 = diagonal_heat_kernel_signature(all.values, all.vectors, 0.0);
  for (Index x = 0; x < 4; ++x) EXPECT_NEAR(h0[x], 1.0 / mt[x], 1e-10);
  EXPECT_THROW(diagonal_heat_kernel_signature(all.values, all.vectors, -0.1), ParameterError);
  EXPECT_THROW(diagonal_heat_kernel_signature(all.values, all.vectors, NAN), ParameterError);
  EXPECT_THROW(diagonal_heat_kernel_signature(all.values.head(2), all.vectors, 0.1),
               ParameterError);
}

TEST(Metrics, TransferErrorHandComputed) {
  Eigen::SparseMatrix<double> P(2, 3);
  P.insert(0, 0) = 1.0;
  P.insert(1, 1) = 0.5;
  P.insert(1, 2) = 0.5;
  Eigen::VectorXd g(2), f(3), m(2);
  g << 1, 2;
  f << 1, 0, 2;  // P f = (1, 1)
  m << 1, 3;
  // ||g - P f||^2 = 3 (0, 1), ||P f||^2 = 4
  EXPECT_NEAR(transfer_error(g, P, f, m), std::sqrt(3.0 / 4.0), 1e-15);
  EXPECT_EQ(transfer_error(P * f, P, f, m), 0.0);
  EXPECT_EQ(transfer_error(Eigen::VectorXd::Zero(2), P, Eigen::VectorXd::Zero(3), m), 0.0);
  EXPECT_THROW(transfer_error(g, P, g, m), InputError);
  EXPECT_THROW(transfer_error(g, P, f, f), InputError);
  // Per vertex, on the fine field's scale (max |f| = 2): |g - P f| / 2 = (0, 0.5).
  const Eigen::VectorXd field = transfer_error_field(g, P, f);
  EXPECT_EQ(field[0], 0.0);
  EXPECT_NEAR(field[1], 0.5, 1e-15);
  EXPECT_THROW(transfer_error_field(f, P, f), InputError);
}

TEST(Metrics, ProjectionDistancesAreOnTheUnitAreaScale) {
  // A unit square (two triangles) and a coarse "mesh" of its corners lifted by 0.5: the
  // identity-like P puts each on its corner, 0.5 away; scaled by 3, still 0.5.
  Mesh square = test::grid(1, 1);
  Mesh lifted = square;
  lifted.V.col(2).setConstant(0.5);
  Eigen::SparseMatrix<double> I(4, 4);
  I.setIdentity();
  EXPECT_LT((projection_distances(square, lifted, I).array() - 0.5).abs().maxCoeff(), 1e-15);
  square.V *= 3.0;
  lifted.V *= 3.0;
  EXPECT_LT((projection_distances(square, lifted, I).array() - 0.5).abs().maxCoeff(), 1e-15);
  EXPECT_EQ(projection_distances(square, square, I).maxCoeff(), 0.0);
  EXPECT_THROW(projection_distances(square, lifted, Eigen::SparseMatrix<double>(3, 4)), InputError);
}

TEST(Metrics, DiagonalHksErrorIsZeroForTheIdentity) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  const SpectralEvaluation e = test::self_evaluation(bunny, 40);
  ASSERT_EQ(e.hks_diag_err.size(), 3u);
  const double times[] = {0.001, 0.01, 0.1};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(e.hks_diag_err[i].t, times[i]);
    EXPECT_LT(e.hks_diag_err[i].err, 1e-8) << times[i];
  }
  EXPECT_EQ(e.coarse_mass.size(), bunny.num_vertices());
  EXPECT_NEAR(e.coarse_mass.sum(), 1.0, 1e-12);
}

TEST(Metrics, DiagonalHksErrorGrowsWithACoarserMesh) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  EvaluationOptions o;
  o.k_eval = 40;
  std::vector<SpectralEvaluation> e;
  for (Index target : {1500, 300}) {
    SimplifyOptions so;
    so.method = SimplifyMethod::Qem;
    so.target_vertices = target;
    const Mesh coarse = simplify(bunny, so).mesh;
    e.push_back(evaluate_spectral(bunny, coarse, closest_point_projection(bunny, coarse.V), o));
  }
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_GT(e[0].hks_diag_err[i].err, 0.0);
    EXPECT_GT(e[1].hks_diag_err[i].err, e[0].hks_diag_err[i].err) << e[0].hks_diag_err[i].t;
  }
  // Small scales see the lost detail most.
  EXPECT_GT(e[1].hks_diag_err[0].err, e[1].hks_diag_err[2].err);
}

TEST(Metrics, DiagonalHksTimesAreTheOptions) {
  const Mesh sphere = test::icosphere(2);
  Eigen::SparseMatrix<double> I(sphere.num_vertices(), sphere.num_vertices());
  I.setIdentity();
  EvaluationOptions o;
  o.k_eval = 10;
  o.hks_times = {0.5, 0.0, 0.02};
  const SpectralEvaluation e = evaluate_spectral(sphere, sphere, I, o);
  ASSERT_EQ(e.hks_diag_err.size(), 3u);
  EXPECT_EQ(e.hks_diag_err[0].t, 0.5);
  EXPECT_EQ(e.hks_diag_err[1].t, 0.0);
  EXPECT_EQ(e.hks_diag_err[2].t, 0.02);
  o.hks_times.clear();
  EXPECT_TRUE(evaluate_spectral(sphere, sphere, I, o).hks_diag_err.empty());
  for (double bad : {-1.0, double(NAN), double(INFINITY)}) {
    o.hks_times = {0.01, bad};
    EXPECT_THROW(evaluate_spectral(sphere, sphere, I, o), ParameterError) << bad;
  }
}
