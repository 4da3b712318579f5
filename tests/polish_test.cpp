// SPDX-License-Identifier: GPL-3.0-or-later
// The spectral polish (SimplifyOptions::polish): its objective's analytic gradient
// against finite differences, and what a polished output keeps and gains.
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/job.h>
#include <specsimp/metrics.h>
#include <specsimp/projection.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "../src/simplify/polish.h"
#include "cli_run.h"
#include "test_meshes.h"

namespace specsimp {
namespace {

const Mesh& bunny() {
  static const Mesh m = read_mesh(test::data_path("bunny.off"));
  return m;
}

/// bunny -> target with the default method and the given polish.
SimplifyResult run(Index target, int steps, int k = 30) {
  SimplifyOptions o;
  o.target_vertices = target;
  o.polish.steps = steps;
  o.polish.k = k;
  return simplify(bunny(), o);
}

/// eval's metrics with the closest-point P, the map the polish works on.
SpectralEvaluation closest(const Mesh& coarse, int k) {
  EvaluationOptions e;
  e.k_eval = k;
  return evaluate_spectral(bunny(), coarse, closest_point_projection(bunny(), coarse.V), e);
}

// Every term of the objective (the functional map at several cuts, through the
// eigenvectors, the mass and the closest points; the eigenvalues at unit area) against
// central differences at vertices spread over the mesh.
TEST(Polish, ObjectiveGradientMatchesFiniteDifferences) {
  const Mesh coarse = run(250, 0).mesh;
  const detail::PolishObjective objective(bunny(), coarse, 20);
  EXPECT_EQ(objective.cuts(), (std::vector<int>{18, 19, 20, 21}));
  MatrixX3d g;
  const double J = objective.value(coarse.V, &g);
  ASSERT_TRUE(std::isfinite(J));
  EXPECT_GT(J, 0.0);
  const double h = 1e-6 * coarse.V.cwiseAbs().maxCoeff();
  int checked = 0;
  for (Index v = 0; v < coarse.num_vertices(); v += 37)
    for (int c = 0; c < 3; ++c) {
      MatrixX3d plus = coarse.V, minus = coarse.V;
      plus(v, c) += h;
      minus(v, c) -= h;
      const double fd = (objective.value(plus) - objective.value(minus)) / (2 * h);
      // A closest point crossing an edge of the input makes the objective kinked there;
      // away from that the two agree to the differences' own error.
      EXPECT_NEAR(g(v, c), fd, 1e-3 * std::max(1.0, std::abs(fd))) << "vertex " << v << " axis " << c;
      ++checked;
    }
  EXPECT_GE(checked, 18);
}

// The polish lowers what it is built for, ||C||_D with the closest-point P at its k,
// and the eigenvalues' error with it; no vertex leaves its ball, no face flips.
TEST(Polish, LowersTheFunctionalMapErrorAndKeepsTheMesh) {
  const SimplifyResult plain = run(300, 0, 30);
  const SimplifyResult polished = run(300, 15, 30);
  EXPECT_EQ(plain.polish_steps, 0);
  EXPECT_GT(polished.polish_steps, 0);
  EXPECT_LE(polished.polish_steps, 15);
  ASSERT_EQ(polished.mesh.F, plain.mesh.F);  // the same collapses, then the moves
  const SpectralEvaluation before = closest(plain.mesh, 30), after = closest(polished.mesh, 30);
  EXPECT_LT(after.CD, 0.95 * before.CD) << before.CD << " -> " << after.CD;
  EXPECT_LT(after.levd, before.levd) << before.levd << " -> " << after.levd;
  double mean_edge = 0.0;
  for (Index t = 0; t < plain.mesh.num_faces(); ++t)
    mean_edge += (plain.mesh.V.row(plain.mesh.F(t, 0)) - plain.mesh.V.row(plain.mesh.F(t, 1))).norm();
  mean_edge /= plain.mesh.num_faces();
  const double largest = (polished.mesh.V - plain.mesh.V).rowwise().norm().maxCoeff();
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(largest, 0.5 * mean_edge);  // max_move 0.1 of each vertex's own edges
  for (Index t = 0; t < plain.mesh.num_faces(); ++t) {
    auto normal = [&](const Mesh& m) {
      const Eigen::Vector3d a = m.V.row(m.F(t, 0)), b = m.V.row(m.F(t, 1)), c = m.V.row(m.F(t, 2));
      return (b - a).cross(c - a).normalized();
    };
    EXPECT_GT(normal(plain.mesh).dot(normal(polished.mesh)), 0.5) << "face " << t;
  }
  // The same output every run.
  EXPECT_EQ(run(300, 15, 30).mesh.V, polished.mesh.V);
}

TEST(Polish, KeptVerticesStay) {
  SimplifyOptions o;
  o.target_vertices = 300;
  o.polish.steps = 5;
  o.polish.k = 20;
  o.keep = {0, 1000, 2000};
  const SimplifyResult r = simplify(bunny(), o);
  ASSERT_EQ(r.kept.size(), 3u);
  for (size_t i = 0; i < 3; ++i)
    EXPECT_EQ(r.mesh.V.row(r.kept[i]), bunny().V.row(o.keep[i])) << o.keep[i];
}

TEST(Polish, RefusesLargeOutputsAndHierarchies) {
  const Mesh camelhead = read_mesh(test::data_path("camelhead.off"));  // 11,381 vertices
  ASSERT_GT(camelhead.num_vertices(), kPolishMaxVertices + 1);
  SimplifyOptions o;
  o.target_vertices = kPolishMaxVertices + 1;
  o.polish.steps = 1;
  try {
    simplify(camelhead, o);
    ADD_FAILURE() << "no ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 10000 vertices"), std::string::npos) << e.what();
  }
  o.target_vertices = kPolishMaxVertices;  // the largest it moves: planned, not refused
  EXPECT_EQ(plan_simplify(camelhead, o).polish_steps, 1);
  SimplifyOptions h;
  h.polish.steps = 1;
  EXPECT_THROW(simplify_hierarchy(bunny(), {1000, 500}, h), ParameterError);
  o.polish.steps = 0;  // off: no limit
  o.target_vertices = 2500;
  EXPECT_NO_THROW(simplify(bunny(), o));
}

// Unset steps: the polish runs on strong reductions by the fast method only (a target of
// at most 1.5 % of the input and kAutoPolishMaxTarget vertices), never in a hierarchy.
TEST(Polish, AutomaticOnStrongReductionsOfTheFastMethod) {
  auto steps = [](Index target, SimplifyMethod method, std::optional<int> asked) {
    SimplifyOptions o;
    o.target_vertices = target;
    o.method = method;
    o.polish.steps = asked;
    return plan_simplify(bunny(), o).polish_steps;
  };
  const auto fast = SimplifyMethod::Fast;
  const Index strong = static_cast<Index>(kAutoPolishMaxTargetShare * bunny().num_vertices());
  EXPECT_EQ(steps(strong, fast, std::nullopt), kAutoPolishSteps);
  EXPECT_EQ(steps(strong + 1, fast, std::nullopt), 0);
  EXPECT_EQ(steps(strong, SimplifyMethod::Qem, std::nullopt), 0);
  EXPECT_EQ(steps(strong, SimplifyMethod::Exact, std::nullopt), 0);
  EXPECT_EQ(steps(strong, fast, 0), 0);
  EXPECT_EQ(steps(600, fast, 7), 7);
  // A large input: at most kAutoPolishMaxTarget vertices, though a larger target is a
  // strong reduction too (and the polish takes it when asked).
  const Mesh large = test::icosphere(7);  // 163,842 vertices: 1.5 % is 2,457
  SimplifyOptions o;
  o.target_vertices = kAutoPolishMaxTarget;
  EXPECT_EQ(plan_simplify(large, o).polish_steps, kAutoPolishSteps);
  o.target_vertices = kAutoPolishMaxTarget + 1;
  EXPECT_EQ(plan_simplify(large, o).polish_steps, 0);
  o.polish.steps = 5;
  EXPECT_EQ(plan_simplify(large, o).polish_steps, 5);
  // A hierarchy to a strong reduction: no polish, no refusal.
  const HierarchyResult h = simplify_hierarchy(bunny(), {200, strong}, SimplifyOptions{});
  EXPECT_EQ(h.run.polish_steps, 0);
  EXPECT_EQ(h.run.plan.polish_steps, 0);
}

// The polish's value does not depend on the thread count (its closest points and
// resolvents run in parallel), and the job, which hands it the input eigenpairs it
// computes for its evaluation, gives simplify()'s output.
TEST(Polish, SameOutputForEveryThreadCountAndFromTheJob) {
  SimplifyOptions o;
  o.target_vertices = 50;
  o.polish.k = 20;
  o.threads = 1;
  const SimplifyResult one = simplify(bunny(), o);
  EXPECT_GT(one.polish_steps, 0);
  o.threads = 2;
  const SimplifyResult two = simplify(bunny(), o);
  EXPECT_EQ(one.mesh.V, two.mesh.V);
  SimplifyJobOptions j;
  j.simplify = o;
  const SimplifyJobResult job = run_simplify_job(bunny(), j, {});
  EXPECT_EQ(job.result.polish_steps, two.polish_steps);
  EXPECT_EQ(job.result.mesh.V, two.mesh.V);
}

// The command line: a usage error in one line, nothing written; the report says how many
// steps ran.
TEST(Polish, CommandLine) {
  const std::filesystem::path out = test::scratch_path("polish_big.off");
  test::expect_one_line(test::run_cli("simplify " + test::data_path("camelhead.off") + " -o " +
                                      out.string() + " --target 10001 --polish 5"),
                        2, {"polish", "at most 10000 vertices"});
  EXPECT_FALSE(std::filesystem::exists(out));
  const std::filesystem::path small = test::scratch_path("polish_small.off"),
                              report = test::scratch_path("polish_small.json");
  const test::CliRun r = test::run_cli("simplify " + test::data_path("bunny.off") + " -o " +
                                       small.string() + " --target 300 --polish 3 --polish-k 20 "
                                       "--no-eval --report " + report.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(test::slurp(report).find("\"polish_steps\": 3"), std::string::npos);
}

}  // namespace
}  // namespace specsimp
