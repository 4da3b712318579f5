// The fast engine's global stage (issue 15: partitions must not cost the low spectrum
// of the whole mesh): a partitioned run stops its partitions at global_stage x target
// and finishes with one partition over the whole mesh and global_k eigenvalues.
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
  EXPECT_LT(ea.levd15, eb.levd15);
  EXPECT_LT(ea.eig_rel_err_100, eb.eig_rel_err_100);
}

TEST(GlobalStage, OnePartitionMeshesAreUnchangedAndThreadsDoNotMatter) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  SimplifyOptions one;
  one.target_vertices = 800;
  const SimplifyResult r = simplify(bunny, one);
  EXPECT_EQ(r.levels.size(), 1u);
  EXPECT_EQ(r.global_k, 0);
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

}  // namespace
}  // namespace specsimp
