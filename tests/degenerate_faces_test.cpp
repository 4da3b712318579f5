// SPDX-License-Identifier: GPL-3.0-or-later
// Zero-area and needle faces, and meshes of several components: the operators keep a
// sound spectrum (issue: a 44-component model with 4 zero-area faces had input
// eigenvalues of -1.2e12), and the evaluation pairs the non-zero eigenvalues.
#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>
#include <specsimp/projection.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "test_meshes.h"

namespace specsimp {
namespace {

/// Splits face f = (a, b, c) at a new vertex m on edge (a, b), offset by `lift` times the
/// edge length towards c's side: faces (a, m, c), (m, b, c) and the sliver (a, b, m),
/// which has zero area for lift 0. The mesh stays manifold and closed.
Mesh with_sliver(const Mesh& mesh, Index f, double lift) {
  Mesh out = mesh;
  const Index a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
  const Eigen::RowVector3d pa = mesh.V.row(a), pb = mesh.V.row(b), pc = mesh.V.row(c);
  const Eigen::RowVector3d mid = 0.5 * (pa + pb);
  const Index m = mesh.num_vertices();
  out.V.conservativeResize(m + 1, 3);
  out.V.row(m) = mid + lift * (pb - pa).norm() * (pc - mid).normalized();
  out.F.conservativeResize(mesh.num_faces() + 2, 3);
  out.F.row(f) << a, m, c;
  out.F.row(mesh.num_faces()) << m, b, c;
  out.F.row(mesh.num_faces() + 1) << a, b, m;
  return out;
}

/// The reference: a dense generalized eigensolve of L built from edge lengths (law of
/// cosines, cot = (b^2 + c^2 - a^2) / 4A) with zero-area faces left out, and barycentric M.
Eigen::VectorXd reference_eigenvalues(const Mesh& mesh) {
  const Index n = mesh.num_vertices();
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(n);
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    double l2[3];  // squared length of the edge opposite corner c
    for (int c = 0; c < 3; ++c)
      l2[c] =
          (mesh.V.row(mesh.F(f, (c + 1) % 3)) - mesh.V.row(mesh.F(f, (c + 2) % 3))).squaredNorm();
    const double area = face_area(mesh, f);
    for (int c = 0; c < 3; ++c) mass[mesh.F(f, c)] += area / 3.0;
    if (area <= 1e-14 * (l2[0] + l2[1] + l2[2])) continue;
    for (int c = 0; c < 3; ++c) {
      const double w = 0.5 * (l2[(c + 1) % 3] + l2[(c + 2) % 3] - l2[c]) / (4.0 * area);
      const Index i = mesh.F(f, (c + 1) % 3), j = mesh.F(f, (c + 2) % 3);
      L(i, j) -= w, L(j, i) -= w, L(i, i) += w, L(j, j) += w;
    }
  }
  const Eigen::VectorXd s = mass.cwiseSqrt().cwiseInverse();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(s.asDiagonal() * L * s.asDiagonal(),
                                                    Eigen::EigenvaluesOnly);
  return es.eigenvalues();
}

Eigen::VectorXd spectrum(const Mesh& mesh, int k) {
  const Mesh unit = unit_area_copy(mesh);
  EigenSolverOptions eo;
  eo.compute_vectors = false;
  return generalized_eigs(cotan_laplacian(unit), barycentric_mass(unit), k, eo).values;
}

TEST(DegenerateFaces, ZeroAreaSliversKeepLPositiveSemidefinite) {
  Mesh mesh = test::icosphere(2);
  for (Index f : {0, 40, 80, 120}) mesh = with_sliver(mesh, f, 0.0);
  const Eigen::SparseMatrix<double> L = cotan_laplacian(mesh);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(L), Eigen::EigenvaluesOnly);
  EXPECT_GT(es.eigenvalues().minCoeff(), -1e-9 * es.eigenvalues().maxCoeff());
  const Eigen::VectorXd ours = spectrum(mesh, 20);
  const Eigen::VectorXd ref = reference_eigenvalues(unit_area_copy(mesh));
  EXPECT_NEAR(ours[0], 0.0, 1e-9);
  for (int i = 1; i < 20; ++i) EXPECT_NEAR(ours[i], ref[i], 1e-8 * ref[i]) << i;
  // And close to the sphere without slivers: a tiny refinement of the same surface.
  const Eigen::VectorXd plain = spectrum(test::icosphere(2), 20);
  for (int i = 1; i < 20; ++i) EXPECT_NEAR(ours[i], plain[i], 0.03 * plain[i]) << i;
}

TEST(DegenerateFaces, NeedlesBeyondTheCotangentBoundAreLeftOut) {
  // Lifted by 1e-9 of the edge: angles of ~2e-9 rad, cotangents ~5e8 > kMaxCotangent.
  Mesh mesh = test::icosphere(2);
  for (Index f : {3, 50}) mesh = with_sliver(mesh, f, 1e-9);
  Eigen::Vector3d cot;
  const Index sliver = mesh.num_faces() - 1;
  EXPECT_FALSE(face_cotangents(mesh.V.row(mesh.F(sliver, 0)).transpose(),
                               mesh.V.row(mesh.F(sliver, 1)).transpose(),
                               mesh.V.row(mesh.F(sliver, 2)).transpose(), &cot));
  const Eigen::VectorXd ours = spectrum(mesh, 12);
  EXPECT_GT(ours.minCoeff(), -1e-9);
  const Eigen::VectorXd plain = spectrum(test::icosphere(2), 12);
  for (int i = 1; i < 12; ++i) EXPECT_NEAR(ours[i], plain[i], 0.03 * plain[i]) << i;
  // A mild needle (lift 1e-3) is an ordinary triangle: it counts.
  Mesh mild = with_sliver(test::icosphere(2), 3, 1e-3);
  const Index last = mild.num_faces() - 1;
  EXPECT_TRUE(face_cotangents(mild.V.row(mild.F(last, 0)).transpose(),
                              mild.V.row(mild.F(last, 1)).transpose(),
                              mild.V.row(mild.F(last, 2)).transpose(), &cot));
}

TEST(DegenerateFaces, SeveralComponentsWithSliversPairNonZeroEigenvalues) {
  // Five closed shells, each with a zero-area sliver.
  Mesh mesh = read_mesh(test::data_path("multiple_objects.off"));
  ASSERT_EQ(mesh_stats(mesh).components, 5);
  for (Index f : {0, 20, 40, 60, 80}) mesh = with_sliver(mesh, f, 0.0);
  const Eigen::VectorXd ours = spectrum(mesh, 20);
  const Eigen::VectorXd ref = reference_eigenvalues(unit_area_copy(mesh));
  EXPECT_EQ(leading_zero_count(ours), 5);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(ours[i], 0.0, 1e-8);
  for (int i = 5; i < 20; ++i) EXPECT_NEAR(ours[i], ref[i], 1e-8 * ref[i]) << i;

  // Evaluated against itself: the comparison is one zero and the non-zero eigenvalues.
  const SpectralEvaluation self = test::self_evaluation(mesh, 30);
  EXPECT_EQ(self.fine_zero_eigenvalues, 5);
  EXPECT_EQ(self.coarse_zero_eigenvalues, 5);
  EXPECT_EQ(self.compared, 30 - 4);
  EXPECT_EQ(self.k_levd_used, 15);
  EXPECT_LT(self.levd, 1e-12);
  EXPECT_LT(self.eig_rel_err_all, 1e-9);
  EXPECT_LT(self.CD, 1e-6);
}

TEST(DegenerateFaces, PairingSkipsTheExtraZerosOfEachSide) {
  // Fine: 3 components; coarse: 2 (one vanished): the non-zero eigenvalues are paired.
  const Eigen::VectorXd fine = (Eigen::VectorXd(6) << 0, 1e-14, -1e-14, 4, 9, 16).finished();
  const Eigen::VectorXd coarse = (Eigen::VectorXd(6) << 1e-14, 0, 4.4, 9.9, 17.6, 30).finished();
  const SpectrumComparison c = compare_spectra(fine, coarse, 2);
  EXPECT_EQ(c.fine_zero_eigenvalues, 3);
  EXPECT_EQ(c.coarse_zero_eigenvalues, 2);
  EXPECT_EQ(c.compared, 4);  // (0, 4, 9, 16) against (0, 4.4, 9.9, 17.6)
  EXPECT_EQ(c.k_levd_used, 2);
  EXPECT_NEAR(c.rel_err_first, 0.1, 1e-12);
  EXPECT_NEAR(c.rel_err_all, 0.1, 1e-12);
  EXPECT_NEAR(c.levd, 0.5 * std::pow(std::sqrt(4.4) - 2.0, 2) / (std::sqrt(4.4) + 2.0), 1e-12);
  // Connected meshes: the first eigenvalues, as before.
  const Eigen::VectorXd one = (Eigen::VectorXd(3) << 0, 2, 3).finished();
  const Eigen::VectorXd other = (Eigen::VectorXd(3) << 1e-15, 2.2, 3.3).finished();
  const SpectrumComparison d = compare_spectra(one, other, 15);
  EXPECT_EQ(d.compared, 3);
  EXPECT_NEAR(d.rel_err_all, 0.1, 1e-12);
}

// An icosphere scaled 1e-7 x 1e-7 x 1: every corner is within 1e-6 rad of 0 or pi, L is
// zero, and its eigenvalues (all zero) once gave a perfect score. It is refused, alone or
// beside a sound component, by simplify() and by the evaluation.
TEST(DegenerateFaces, ComponentWithoutStiffnessIsRefused) {
  Mesh needle = test::icosphere(2);
  needle.V.col(0) *= 1e-7;
  needle.V.col(1) *= 1e-7;
  EXPECT_TRUE(cotan_laplacian(needle).norm() == 0.0);
  EXPECT_THROW(check_laplacian_defined(needle), InputError);
  SimplifyOptions o;
  o.ratio = 0.5;
  EXPECT_THROW(simplify(needle, o), InputError);
  const Eigen::SparseMatrix<double> identity = closest_point_projection(needle, needle.V);
  EXPECT_THROW(evaluate_spectral(needle, needle, identity), InputError);

  const Mesh sound = test::icosphere(2);
  const Mesh both = test::side_by_side(sound, needle, Eigen::RowVector3d(3, 0, 0));
  try {
    check_laplacian_defined(both);
    ADD_FAILURE() << "a needle component was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("component 1"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(check_laplacian_defined(sound));
}

}  // namespace
}  // namespace specsimp
