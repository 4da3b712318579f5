// SPDX-License-Identifier: GPL-3.0-or-later
// simplify_hierarchy(): every level from one run, P from the input and between
// consecutive levels, and a two-grid cycle built from them that converges.
#include <specsimp/edit_mesh.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>
#include <specsimp/projection.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>

#include "test_meshes.h"

namespace specsimp {
namespace {

double max_abs(const Eigen::SparseMatrix<double>& A) {
  double m = 0;
  for (int c = 0; c < A.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
      m = std::max(m, std::abs(it.value()));
  return m;
}

/// The properties every hierarchy has: the counts asked for, in order, P shapes, rows
/// summing to 1, P of each level the product of its P_step and the level before's.
void expect_consistent(const Mesh& input, const HierarchyResult& h,
                       const std::vector<Index>& counts) {
  ASSERT_EQ(h.levels.size(), counts.size());
  Index before = input.num_vertices();
  for (size_t i = 0; i < counts.size(); ++i) {
    const HierarchyLevel& l = h.levels[i];
    SCOPED_TRACE("level " + std::to_string(i));
    EXPECT_EQ(l.target, counts[i]);
    EXPECT_TRUE(l.reached_target);
    EXPECT_EQ(l.mesh.num_vertices(), counts[i]);
    EXPECT_EQ(l.P.rows(), l.mesh.num_vertices());
    EXPECT_EQ(l.P.cols(), input.num_vertices());
    EXPECT_EQ(l.P_step.rows(), l.mesh.num_vertices());
    EXPECT_EQ(l.P_step.cols(), before);
    const Eigen::VectorXd sums = l.P * Eigen::VectorXd::Ones(input.num_vertices());
    EXPECT_LT((sums.array() - 1.0).abs().maxCoeff(), 1e-12);
    const Eigen::SparseMatrix<double> product =
        i == 0 ? l.P_step : Eigen::SparseMatrix<double>(l.P_step * h.levels[i - 1].P);
    EXPECT_LT(max_abs(product - l.P), 1e-12);
    std::string why;
    EXPECT_TRUE(EditMesh(l.mesh).validate(&why)) << why;
    before = l.mesh.num_vertices();
  }
  EXPECT_EQ(h.run.mesh.num_vertices(), counts.back());
  EXPECT_EQ(h.run.mesh.V, h.levels.back().mesh.V);
  EXPECT_EQ(h.run.mesh.F, h.levels.back().mesh.F);
}

TEST(Hierarchy, FastLevelsFromOneRun) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  SimplifyOptions o;
  o.partitions = 4;
  const std::vector<Index> counts = {2500, 1200, 600, 300};
  const HierarchyResult h = simplify_hierarchy(bunny, {600, 2500, 300, 1200}, o);
  expect_consistent(bunny, h, counts);
  // One run: the plan is simplify()'s to the coarsest level.
  EXPECT_EQ(h.run.plan.target, 300);
  EXPECT_EQ(h.run.target_vertices, 300);
  // Every level keeps the low spectrum about as well as a run of its own to that count.
  for (size_t i = 0; i < counts.size(); ++i) {
    SimplifyOptions own = o;
    own.target_vertices = counts[i];
    const SimplifyResult direct = simplify(bunny, own);
    EvaluationOptions eo;
    eo.k_eval = 30;
    const SpectralEvaluation a = evaluate_spectral(bunny, h.levels[i].mesh, h.levels[i].P, eo);
    const SpectralEvaluation b = evaluate_spectral(bunny, direct.mesh, direct.P, eo);
    SCOPED_TRACE("level " + std::to_string(counts[i]));
    EXPECT_LT(a.eig_rel_err_all, 1.5 * b.eig_rel_err_all + 1e-3);
    EXPECT_LT(a.CL, 1.5 * b.CL + 1.0);
  }
}

TEST(Hierarchy, SeveralComponents) {
  // Each snapshot is the mesh as the run's end would leave it, the components' area
  // shares restored on a copy, while the run goes on from the mesh as it was.
  const Mesh big = test::icosphere(3), small = test::icosphere(2, 0.4);  // 642 + 162
  const Mesh m = test::side_by_side(big, small, Eigen::RowVector3d(2.0, 0.0, 0.0));
  const std::vector<Index> counts = {600, 300, 150};
  const HierarchyResult h = simplify_hierarchy(m, counts, SimplifyOptions{});
  expect_consistent(m, h, counts);
  SimplifyOptions own;
  own.target_vertices = counts.back();
  const SimplifyResult direct = simplify(m, own);
  EXPECT_EQ(h.run.levels.size(), direct.levels.size());
}

TEST(Hierarchy, SameLevelsForAnyThreadCount) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  SimplifyOptions o;
  o.partitions = 4;
  o.threads = 1;
  const HierarchyResult one = simplify_hierarchy(bunny, {2000, 800}, o);
  o.threads = 2;
  const HierarchyResult two = simplify_hierarchy(bunny, {2000, 800}, o);
  ASSERT_EQ(one.levels.size(), two.levels.size());
  for (size_t i = 0; i < one.levels.size(); ++i) {
    EXPECT_EQ(one.levels[i].mesh.V, two.levels[i].mesh.V);
    EXPECT_EQ(one.levels[i].mesh.F, two.levels[i].mesh.F);
    EXPECT_EQ(max_abs(one.levels[i].P - two.levels[i].P), 0.0);
  }
}

TEST(Hierarchy, EveryMethod) {
  const Mesh sphere = test::icosphere(2);  // 162 vertices
  for (SimplifyMethod m : {SimplifyMethod::Exact, SimplifyMethod::Qem, SimplifyMethod::Lowpass,
                           SimplifyMethod::Uniform}) {
    SimplifyOptions o;
    o.method = m;
    if (m == SimplifyMethod::Exact) o.k = 8;
    SCOPED_TRACE(method_name(m));
    const std::vector<Index> counts = {120, 70, 40};
    expect_consistent(sphere, simplify_hierarchy(sphere, counts, o), counts);
  }
}

TEST(Hierarchy, LandmarksAreInEveryLevel) {
  const Mesh sphere = test::icosphere(3);  // 642 vertices
  const std::vector<Index> keep = {5, 77, 300, 641, 77};
  for (SimplifyMethod m : {SimplifyMethod::Fast, SimplifyMethod::Qem}) {
    SCOPED_TRACE(method_name(m));
    SimplifyOptions o;
    o.method = m;
    o.keep = keep;
    const HierarchyResult h = simplify_hierarchy(sphere, {400, 150, 60}, o);
    for (const HierarchyLevel& l : h.levels) {
      ASSERT_EQ(l.kept.size(), keep.size());
      for (size_t i = 0; i < keep.size(); ++i) {
        EXPECT_EQ(l.mesh.V.row(l.kept[i]), sphere.V.row(keep[i]));
        EXPECT_EQ(l.P.coeff(l.kept[i], keep[i]), 1.0);
      }
    }
    EXPECT_EQ(h.run.kept, h.levels.back().kept);
  }
}

TEST(Hierarchy, RefusesBadLevels) {
  const Mesh sphere = test::icosphere(2);  // 162 vertices
  SimplifyOptions o;
  EXPECT_THROW(simplify_hierarchy(sphere, {}, o), ParameterError);
  EXPECT_THROW(simplify_hierarchy(sphere, {100, 100}, o), ParameterError);
  EXPECT_THROW(simplify_hierarchy(sphere, {162}, o), ParameterError);
  EXPECT_THROW(simplify_hierarchy(sphere, {0}, o), ParameterError);
  o.target_vertices = 50;
  EXPECT_THROW(simplify_hierarchy(sphere, {100}, o), ParameterError);
}

/// Gauss-Seidel sweeps on A x = b (A symmetric: forward, then backward).
void gauss_seidel(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
                  Eigen::VectorXd& x, int sweeps) {
  for (int s = 0; s < sweeps; ++s)
    for (int pass = 0; pass < 2; ++pass)
      for (Index ii = 0; ii < A.cols(); ++ii) {
        const Index i = pass == 0 ? ii : A.cols() - 1 - ii;
        double diag = 0, sum = b[i];
        for (Eigen::SparseMatrix<double>::InnerIterator it(A, i); it; ++it)
          if (it.row() == i)
            diag = it.value();
          else
            sum -= it.value() * x[it.row()];
        x[i] = sum / diag;
      }
}

/// P_step's transpose with its rows scaled to sum 1: each fine vertex takes the values
/// of the coarse vertices it was merged into (none: removed at placement 0 or 1).
Eigen::SparseMatrix<double> merged_into(const Eigen::SparseMatrix<double>& P_step) {
  Eigen::SparseMatrix<double> R = P_step.transpose();
  const Eigen::VectorXd sums = R * Eigen::VectorXd::Ones(R.cols());
  Eigen::VectorXd scale(sums.size());
  for (Index i = 0; i < sums.size(); ++i) scale[i] = sums[i] > 0 ? 1.0 / sums[i] : 0.0;
  return scale.asDiagonal() * R;
}

/// Relative residual after `cycles` two-grid V-cycles on the screened Poisson problem
/// (L + M) x = M f of `fine`, with Galerkin coarse matrices R^T A R from `R` (fine by
/// coarse), or smoothing alone without R.
double two_grid_residual(const Mesh& fine, const Eigen::SparseMatrix<double>* R, int cycles) {
  const Eigen::VectorXd mass = barycentric_mass(fine);
  Eigen::SparseMatrix<double> M(mass.size(), mass.size());
  for (Index v = 0; v < mass.size(); ++v) M.insert(v, v) = mass[v];
  const Eigen::SparseMatrix<double> A = cotan_laplacian(fine) + M;
  Eigen::VectorXd f(fine.num_vertices());
  for (Index v = 0; v < fine.num_vertices(); ++v)
    f[v] = std::sin(3 * fine.V(v, 0)) + fine.V(v, 1) * fine.V(v, 2);
  const Eigen::VectorXd b = M * f;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> coarse;
  if (R) coarse.compute(Eigen::SparseMatrix<double>(R->transpose() * A * *R));
  for (int c = 0; c < cycles; ++c) {
    gauss_seidel(A, b, x, 2);
    if (R) x += *R * coarse.solve(Eigen::VectorXd(R->transpose() * (b - A * x)));
    gauss_seidel(A, b, x, 2);
  }
  return (b - A * x).norm() / b.norm();
}

TEST(Hierarchy, TwoGridCycleWithItsProlongationConverges) {
  const Mesh bunny = unit_area_copy(read_mesh(test::data_path("bunny.off")));
  const HierarchyResult h = simplify_hierarchy(bunny, {800}, SimplifyOptions{});
  const Eigen::SparseMatrix<double> R = prolongation(h.levels[0].mesh, bunny);
  ASSERT_EQ(R.rows(), bunny.num_vertices());
  ASSERT_EQ(R.cols(), 800);
  const double smoothing = two_grid_residual(bunny, nullptr, 10);
  const double two_grid = two_grid_residual(bunny, &R, 10);
  EXPECT_LT(two_grid, 1e-5);
  EXPECT_LT(two_grid, 1e-4 * smoothing);
  // Prolonging by P_step's transpose instead barely beats the smoother alone.
  const Eigen::SparseMatrix<double> merged = merged_into(h.levels[0].P_step);
  EXPECT_GT(two_grid_residual(bunny, &merged, 10), 0.1 * smoothing);
}

}  // namespace
}  // namespace specsimp
