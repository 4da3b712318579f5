// SPDX-License-Identifier: GPL-3.0-or-later
// The fast engine's global stage (issue 15: partitions must not cost the low spectrum
// of the whole mesh): a partitioned run stops its partitions at global_stage x target
// and finishes with one partition over the whole mesh and global_k eigenvalues; a
// one-partition run stops at final_stage x target and finishes with more eigenvalues.
#include <specsimp/edit_mesh.h>
#include <specsimp/io.h>
#include <specsimp/metrics.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>

#include "test_meshes.h"

namespace specsimp {
namespace {

SimplifyOptions partitioned(Index target) {
  SimplifyOptions o;
  o.target_vertices = target;
  o.partitions = 4;
  return o;
}

TEST(GlobalStage, PartitionedRunsEndWithOneGlobalLevel) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  const SimplifyResult r = simplify(bunny, partitioned(600));
  ASSERT_TRUE(r.reached_target) << r.message;
  ASSERT_GE(r.levels.size(), 2u);
  EXPECT_EQ(r.levels.front().partitions, 4);
  EXPECT_FALSE(r.levels.front().global);
  EXPECT_EQ(r.levels.front().vertices_after, 1200);  // global_stage 2 x target
  const LevelReport& last = r.levels.back();
  EXPECT_TRUE(last.global);
  EXPECT_EQ(last.partitions, 1);
  EXPECT_EQ(last.vertices_after, 600);
  // global_k default: target / 20 = 30, at least k (30), at most 100.
  EXPECT_EQ(last.k, 30);
  EXPECT_EQ(r.global_k, 30);
  EditMesh check(r.mesh);
  std::string why;
  EXPECT_TRUE(check.validate(&why)) << why;
}

TEST(GlobalStage, KeepsTheWholeMeshsSpectrumBetterThanPartitionsAlone) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  SimplifyOptions with = partitioned(500), without = partitioned(500);
  without.fast.global_stage = 1.0;
  const SimplifyResult a = simplify(bunny, with), b = simplify(bunny, without);
  ASSERT_TRUE(a.reached_target && b.reached_target);
  EXPECT_EQ(b.levels.size(), 1u);
  EXPECT_EQ(b.global_k, 0);
  EvaluationOptions eo;
  eo.k_eval = 30;
  const SpectralEvaluation ea = evaluate_spectral(bunny, a.mesh, a.P, eo);
  const SpectralEvaluation eb = evaluate_spectral(bunny, b.mesh, b.P, eo);
  EXPECT_LT(ea.levd, eb.levd);
  EXPECT_LT(ea.eig_rel_err_all, eb.eig_rel_err_all);
}

TEST(GlobalStage, ThreadsDoNotMatter) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  SimplifyOptions o = partitioned(700);
  o.fast.global_k = 40;
  o.threads = 1;
  const SimplifyResult s1 = simplify(bunny, o);
  o.threads = 2;
  const SimplifyResult s2 = simplify(bunny, o);
  EXPECT_EQ(s1.levels.back().k, 40);
  EXPECT_EQ(s1.mesh.V, s2.mesh.V);
  EXPECT_EQ(s1.mesh.F, s2.mesh.F);
}

/// One partition: the level stops at final_stage x target and the final stage (one
/// partition, 2k eigenvalues, a key weighted toward the first k/2) finishes. It
/// keeps the eigenvalues beyond k better than one level at k, and the first ones
/// within a margin.
TEST(GlobalStage, OnePartitionMeshesEndWithTheFinalStage) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  SimplifyOptions with;
  with.target_vertices = 600;
  SimplifyOptions without = with;
  without.fast.final_stage = 1.0;
  const SimplifyResult a = simplify(bunny, with), b = simplify(bunny, without);
  ASSERT_TRUE(a.reached_target) << a.message;
  ASSERT_EQ(a.levels.size(), 2u);
  EXPECT_FALSE(a.levels[0].global);
  EXPECT_EQ(a.levels[0].vertices_after, 1800);
  EXPECT_TRUE(a.levels[1].global);
  EXPECT_EQ(a.levels[1].k, 60);
  EXPECT_EQ(a.global_k, 60);
  ASSERT_EQ(b.levels.size(), 1u);
  EXPECT_EQ(b.global_k, 0);
  EvaluationOptions eo;  // k_eval 100
  const SpectralEvaluation ea = evaluate_spectral(bunny, a.mesh, a.P, eo);
  const SpectralEvaluation eb = evaluate_spectral(bunny, b.mesh, b.P, eo);
  // It trades some of the first eigenvalues' accuracy, far below QEM's, for the rest:
  // measured error 1-100 0.038 vs 0.047, L_evd 1-15 0.00014 vs 0.000073 (QEM 0.0028).
  EXPECT_LT(ea.eig_rel_err_all, 0.95 * eb.eig_rel_err_all);
  EXPECT_LT(ea.levd, 3.0 * eb.levd);
  EditMesh check(a.mesh);
  std::string why;
  EXPECT_TRUE(check.validate(&why)) << why;
}

/// The final stage's eigenvalue count: on a coarse mesh whose eigenvalues repeat, the
/// estimates of the highest tracked ones are noise. Sphere 642 -> 300, measured L_evd
/// 1-15 0.0019 with the default 2k = 60 against QEM's 0.0044; tracking 100 from 2 x
/// target it was 0.035 (bench/results/speed.md, session 14).
TEST(GlobalStage, TheFinalStageKeepsACoarseSphereAheadOfQem) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  SimplifyOptions o;
  o.target_vertices = 300;
  const SimplifyResult fast = simplify(sphere, o);
  o.method = SimplifyMethod::Qem;
  const SimplifyResult qem = simplify(sphere, o);
  ASSERT_TRUE(fast.reached_target && qem.reached_target);
  EXPECT_EQ(fast.global_k, 60);
  EvaluationOptions eo;  // k_eval 100
  const SpectralEvaluation f = evaluate_spectral(sphere, fast.mesh, fast.P, eo);
  const SpectralEvaluation q = evaluate_spectral(sphere, qem.mesh, qem.P, eo);
  EXPECT_LT(f.levd, 0.7 * q.levd);
  EXPECT_LT(f.eig_rel_err_all, q.eig_rel_err_all);
}

/// FastOptions::cost_head: the final stage's key with and without the weighting differ
/// (the head changes which collapses win), and weighting toward the head keeps the
/// first eigenvalues better.
TEST(GlobalStage, TheCostHeadKeepsTheFirstEigenvalues) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  SimplifyOptions weighted;
  weighted.target_vertices = 600;
  SimplifyOptions plain = weighted;
  plain.fast.cost_head = 0;
  const SimplifyResult a = simplify(bunny, weighted), b = simplify(bunny, plain);
  EXPECT_EQ(a.plan.levels.back().cost_head, 15);
  EXPECT_EQ(b.plan.levels.back().cost_head, 0);
  EXPECT_NE(a.mesh.V, b.mesh.V);
  EvaluationOptions eo;
  eo.k_eval = 30;
  EXPECT_LT(evaluate_spectral(bunny, a.mesh, a.P, eo).levd,
            evaluate_spectral(bunny, b.mesh, b.P, eo).levd);
}

}  // namespace
}  // namespace specsimp
