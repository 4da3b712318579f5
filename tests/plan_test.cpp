// SPDX-License-Identifier: GPL-3.0-or-later
// plan_simplify(): the defaults, partitions, levels and global stage simplify() runs.
#include <specsimp/errors.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>

#include <limits>

#include "test_meshes.h"

namespace specsimp {
namespace {

SimplifyOptions to(Index target, int partitions = 0, SimplifyMethod method = SimplifyMethod::Fast) {
  SimplifyOptions o;
  o.method = method;
  o.target_vertices = target;
  if (partitions > 0) o.partitions = partitions;  // 0: automatic
  return o;
}

void expect_level(const PlannedLevel& l, int partitions, Index target, int k, bool global) {
  EXPECT_EQ(l.partitions, partitions);
  EXPECT_EQ(l.target, target);
  EXPECT_EQ(l.k, k);
  EXPECT_EQ(l.global, global);
}

TEST(Plan, OnePartitionEndsWithTheFinalStage) {
  const Mesh sphere = test::icosphere(4);  // 2562 vertices: one partition
  const SimplifyPlan plan = plan_simplify(sphere, to(600));
  EXPECT_EQ(plan.method, SimplifyMethod::Fast);
  EXPECT_EQ(plan.input_vertices, 2562);
  EXPECT_EQ(plan.target, 600);
  EXPECT_EQ(plan.k, 30);
  EXPECT_EQ(plan.partitions, 1);
  EXPECT_EQ(plan.vertices_per_partition, 10000);
  ASSERT_EQ(plan.levels.size(), 2u);
  // The level stops at final_stage (3) x target; the final stage tracks 2k = 60
  // eigenvalues with a key weighted toward the first k/2 = 15.
  expect_level(plan.levels[0], 1, 1800, 30, false);
  EXPECT_EQ(plan.levels[0].cost_head, 0);
  expect_level(plan.levels[1], 1, 600, 60, true);
  EXPECT_EQ(plan.levels[1].cost_head, 15);
  EXPECT_TRUE(plan.global_stage);
  EXPECT_EQ(plan.global_stage_from, 1800);
  EXPECT_EQ(plan.global_k, 60);
  EXPECT_GE(plan.threads, 1);
}

TEST(Plan, SmallMeshFinalStageKeepsAThirdOfTheTarget) {
  const Mesh sphere = test::icosphere(2);  // 162 vertices
  const SimplifyPlan plan = plan_simplify(sphere, to(80));
  ASSERT_EQ(plan.levels.size(), 2u);
  expect_level(plan.levels[0], 1, 161, 30, false);  // 3 x 80 is past the input
  expect_level(plan.levels[1], 1, 80, 26, true);    // 60, at most target / 3
  EXPECT_EQ(plan.levels[1].cost_head, 15);
}

TEST(Plan, FinalStageAndCostHeadCanBeTurnedOff) {
  const Mesh sphere = test::icosphere(4);
  SimplifyOptions o = to(600);
  o.fast.final_stage = 1.0;
  SimplifyPlan plan = plan_simplify(sphere, o);
  ASSERT_EQ(plan.levels.size(), 1u);
  expect_level(plan.levels[0], 1, 600, 30, false);
  EXPECT_FALSE(plan.global_stage);
  EXPECT_EQ(plan.global_stage_from, 600);
  EXPECT_EQ(plan.global_k, 0);
  o = to(600);
  o.fast.cost_head = 0;  // plain L_evd in the final stage
  plan = plan_simplify(sphere, o);
  ASSERT_EQ(plan.levels.size(), 2u);
  EXPECT_EQ(plan.levels[1].cost_head, 0);
  o.fast.cost_head = 10;
  o.fast.global_k = 60;
  plan = plan_simplify(sphere, o);
  EXPECT_EQ(plan.levels[1].k, 60);
  EXPECT_EQ(plan.levels[1].cost_head, 10);
  o.fast.cost_head = -2;
  EXPECT_THROW(plan_simplify(sphere, o), ParameterError);
  o = to(600);
  o.fast.final_stage = std::numeric_limits<double>::infinity();
  EXPECT_THROW(plan_simplify(sphere, o), ParameterError);
}

TEST(Plan, DefaultKIsLoweredToAThirdOfTheVertices) {
  const Mesh sphere = test::icosphere(1);  // 42 vertices
  EXPECT_EQ(plan_simplify(sphere, to(20)).k, 14);
}

TEST(Plan, ForcedPartitionsEndWithTheGlobalStage) {
  const Mesh sphere = test::icosphere(4);  // 2562 vertices; k 30: 90 vertices per partition
  const SimplifyPlan plan = plan_simplify(sphere, to(600, 4));
  EXPECT_EQ(plan.partitions, 4);
  EXPECT_TRUE(plan.global_stage);
  EXPECT_EQ(plan.global_stage_from, 1200);  // global_stage 2 x target
  EXPECT_EQ(plan.global_k, 30);             // target / 20 = 30 within [k = 30, 100]
  ASSERT_EQ(plan.levels.size(), 2u);
  expect_level(plan.levels[0], 4, 1200, 30, false);
  expect_level(plan.levels[1], 1, 600, 30, true);
}

TEST(Plan, StrongReductionsRunOnOnePartition) {
  const Mesh sphere = test::icosphere(6);  // 40962 vertices: 4 automatic partitions
  const SimplifyPlan above = plan_simplify(sphere, to(615));  // 1.501 % of the input
  EXPECT_EQ(above.partitions, 4);
  EXPECT_EQ(above.levels.back().k, 30);  // the global stage: target / 20, at least k
  const SimplifyPlan at = plan_simplify(sphere, to(614));  // 1.499 %
  EXPECT_EQ(at.partitions, 1);
  ASSERT_EQ(at.levels.size(), 2u);
  expect_level(at.levels[0], 1, 1842, 30, false);  // the final stage from 3 x target
  expect_level(at.levels[1], 1, 614, 60, true);
  // A final stage that tracks 100 eigenvalues starts no later than at 20,000 vertices
  // (at most half the input); one of fewer at 3 x target.
  const Mesh large = test::grid(400, 400);  // 160,801 vertices: 16 automatic partitions
  const SimplifyPlan hundred = plan_simplify(large, to(2400));  // 1.49 %, target / 20 = 120
  EXPECT_EQ(hundred.partitions, 1);
  EXPECT_EQ(hundred.global_k, 100);
  EXPECT_EQ(hundred.global_stage_from, 20000);
  EXPECT_EQ(plan_simplify(large, to(1600)).global_stage_from, 4800);  // k 80
  SimplifyOptions asked = to(1600);
  asked.fast.global_k = 100;
  EXPECT_EQ(plan_simplify(large, asked).global_stage_from, 20000);
  const Mesh small = test::grid(150, 150);  // 22,801 vertices: 2 automatic partitions
  SimplifyOptions half = to(300);
  half.fast.global_k = 100;
  EXPECT_EQ(plan_simplify(small, half).partitions, 1);
  EXPECT_EQ(plan_simplify(small, half).global_stage_from, 11400);
  half.fast.final_stage = 50;  // 15,000 vertices: a later start is kept
  EXPECT_EQ(plan_simplify(small, half).global_stage_from, 15000);
  // Partitions the caller asked for, directly or by their size, are kept.
  EXPECT_EQ(plan_simplify(sphere, to(614, 4)).partitions, 4);
  SimplifyOptions sized = to(614);
  sized.vertices_per_partition = 10000;
  EXPECT_EQ(plan_simplify(sphere, sized).partitions, 4);
  // The exact engine keeps its partitions at every target.
  EXPECT_GT(plan_simplify(sphere, to(614, 0, SimplifyMethod::Exact)).partitions, 1);
  // So do inputs of several components (their global stage has one piece per component).
  const Mesh two = test::side_by_side(sphere, sphere, Eigen::RowVector3d(3, 0, 0));
  EXPECT_EQ(plan_simplify(two, to(1200)).partitions, 8);  // 1.46 % of 81,924 vertices
  EXPECT_EQ(plan_simplify(two, to(1200)).whole_mesh_from, 0);
  EXPECT_EQ(at.whole_mesh_from, 0);
}

TEST(Plan, StrongReductionsOfLargeInputsEndOnTheWholeMesh) {
  // Above one_partition_vertices (250,000) one whole-mesh eigenbasis from the input costs
  // too much: the partitions take it down to 250,000 vertices, then one partition (k,
  // the one-partition key) to 3 x target but no later than 20,000 vertices, then the
  // final stage; strong is 1.5 % of 250,000 = 3,750 there.
  const Mesh large = test::grid(600, 500);  // 301,101 vertices: 30 automatic partitions
  const SimplifyPlan plan = plan_simplify(large, to(3000));
  EXPECT_EQ(plan.partitions, 30);
  EXPECT_EQ(plan.whole_mesh_from, 250000);
  EXPECT_EQ(plan.global_stage_from, 20000);
  EXPECT_EQ(plan.step_weight, 0.0);  // the partition levels keep the partitioned key
  EXPECT_EQ(plan.geometric_weight, 300.0);
  ASSERT_EQ(plan.levels.size(), 3u);
  expect_level(plan.levels[0], 30, 250000, 30, false);
  EXPECT_FALSE(plan.levels[0].whole);
  EXPECT_EQ(plan.levels[0].step_weight, 0.0);
  EXPECT_EQ(plan.levels[0].geometric_weight, 300.0);
  expect_level(plan.levels[1], 1, 20000, 30, false);
  EXPECT_TRUE(plan.levels[1].whole);
  EXPECT_EQ(plan.levels[1].cost_head, 0);
  for (int i : {1, 2}) {
    EXPECT_EQ(plan.levels[i].step_weight, 2.0) << i;
    EXPECT_EQ(plan.levels[i].geometric_weight, 30.0) << i;
  }
  expect_level(plan.levels[2], 1, 3000, 100, true);  // target / 20 = 150, at most 100
  EXPECT_EQ(plan.levels[2].cost_head, 15);
  // Above 1.5 % of 250,000: the partitions' plan.
  const SimplifyPlan above = plan_simplify(large, to(3751));
  EXPECT_EQ(above.whole_mesh_from, 0);
  EXPECT_EQ(above.global_stage_from, 20000);
  for (const PlannedLevel& l : above.levels) EXPECT_FALSE(l.whole);
  // The bound is an option: 1.5 % of 20,000 is 300; the final stage from half the bound.
  const Mesh sphere = test::icosphere(6);  // 40962 vertices: 4 automatic partitions
  SimplifyOptions o = to(300);
  o.fast.one_partition_vertices = 20000;
  EXPECT_EQ(plan_simplify(sphere, o).whole_mesh_from, 20000);
  EXPECT_EQ(plan_simplify(sphere, o).global_stage_from, 10000);
  EXPECT_EQ(plan_simplify(sphere, o).partitions, 4);
  o.target_vertices = 301;
  EXPECT_EQ(plan_simplify(sphere, o).whole_mesh_from, 0);
  // A bound at or above the input: one partition from the input, as below 250,000.
  o.target_vertices = 300;
  o.fast.one_partition_vertices = 40962;
  EXPECT_EQ(plan_simplify(sphere, o).partitions, 1);
  EXPECT_EQ(plan_simplify(sphere, o).whole_mesh_from, 0);
  // A final stage that starts above the bound leaves the whole-mesh level nothing.
  o.fast.one_partition_vertices = 20000;
  o.fast.final_stage = 100;  // 30,000 vertices
  const SimplifyPlan late = plan_simplify(sphere, o);
  EXPECT_EQ(late.whole_mesh_from, 0);
  EXPECT_EQ(late.global_stage_from, 30000);
  EXPECT_TRUE(late.levels.back().global);
  EXPECT_EQ(late.levels.back().step_weight, 2.0);
  // Partitions the caller sized are kept.
  o.fast.final_stage = 3;
  o.vertices_per_partition = 10000;
  EXPECT_EQ(plan_simplify(sphere, o).whole_mesh_from, 0);
}

TEST(Plan, LevelsHalveThePartitionsUntilTheirFloorsFit) {
  // 16 x 90 and 8 x 90 exceed global_stage_from = 600, 4 x 90 does not.
  const Mesh sphere = test::icosphere(5);  // 10242 vertices
  const SimplifyPlan plan = plan_simplify(sphere, to(300, 16));
  ASSERT_EQ(plan.levels.size(), 4u);
  expect_level(plan.levels[0], 16, 1440, 30, false);
  expect_level(plan.levels[1], 8, 720, 30, false);
  expect_level(plan.levels[2], 4, 600, 30, false);
  expect_level(plan.levels[3], 1, 300, 30, true);
  // p = 5 over two levels is 2 and 4 partitions: c 2^(L-1) with c = 5 / 2.
  const SimplifyPlan five = plan_simplify(test::icosphere(4), to(100, 5));
  EXPECT_EQ(five.partitions, 4);
  ASSERT_EQ(five.levels.size(), 3u);
  expect_level(five.levels[0], 4, 360, 30, false);
  expect_level(five.levels[1], 2, 200, 30, false);
}

TEST(Plan, GlobalKRule) {
  const Mesh sphere = test::icosphere(5);
  // target / 20 = 200, clamped to 100.
  EXPECT_EQ(plan_simplify(sphere, to(4000, 2)).global_k, 100);
  // One partition: 2k, however large the target.
  EXPECT_EQ(plan_simplify(sphere, to(2500)).global_k, 60);
  // A strong reduction's one partition: target / 20 when that is more than 2k.
  const Mesh large = test::grid(400, 400);  // 160,801 vertices: 16 automatic partitions
  EXPECT_EQ(plan_simplify(large, to(1600)).partitions, 1);
  EXPECT_EQ(plan_simplify(large, to(1600)).global_k, 80);
  EXPECT_EQ(plan_simplify(large, to(2400)).global_k, 100);
  EXPECT_EQ(plan_simplify(large, to(1000)).global_k, 60);
  // target / 20 = 3, raised to k = 30, then lowered to target / 3 = 20.
  EXPECT_EQ(plan_simplify(test::icosphere(4), to(60, 4)).global_k, 20);
  SimplifyOptions o = to(600, 4);
  o.fast.global_k = 40;
  EXPECT_EQ(plan_simplify(sphere, o).global_k, 40);
  EXPECT_EQ(plan_simplify(sphere, o).levels.back().k, 40);
  o.fast.global_stage = 1.0;
  const SimplifyPlan none = plan_simplify(sphere, o);
  EXPECT_FALSE(none.global_stage);
  EXPECT_EQ(none.global_k, 0);
  EXPECT_EQ(none.levels.back().target, 600);
  EXPECT_FALSE(none.levels.back().global);
}

TEST(Plan, ExactEngineHasNoGlobalStage) {
  // 2562 / 200 = 13 partitions, k 15: 13 x 45 exceeds 500, 6 x 45 does not.
  const SimplifyPlan plan = plan_simplify(test::icosphere(4), to(500, 0, SimplifyMethod::Exact));
  EXPECT_EQ(plan.k, 15);
  EXPECT_EQ(plan.vertices_per_partition, 200);
  EXPECT_EQ(plan.partitions, 12);
  EXPECT_FALSE(plan.global_stage);
  ASSERT_EQ(plan.levels.size(), 2u);
  expect_level(plan.levels[0], 12, 540, 15, false);
  expect_level(plan.levels[1], 6, 500, 15, false);
}

TEST(Plan, BaselinesHaveNoLevels) {
  const Mesh sphere = test::icosphere(3);
  const SimplifyPlan qem = plan_simplify(sphere, to(100, 0, SimplifyMethod::Qem));
  EXPECT_EQ(qem.k, 0);
  EXPECT_EQ(qem.partitions, 0);
  EXPECT_TRUE(qem.levels.empty());
  EXPECT_EQ(plan_simplify(sphere, to(100, 0, SimplifyMethod::Lowpass)).k, 15);
}

TEST(Plan, BadOptionsThrow) {
  const Mesh sphere = test::icosphere(2);
  SimplifyOptions o = to(80);
  o.k = 60;  // needs 180 vertices
  EXPECT_THROW(plan_simplify(sphere, o), ParameterError);
  EXPECT_THROW(plan_simplify(sphere, SimplifyOptions{}), ParameterError);  // no target
  EXPECT_THROW(plan_simplify(sphere, to(162)), ParameterError);
  EXPECT_THROW(plan_simplify(sphere, to(80, 163)), ParameterError);
  o = to(80);
  o.fast.placements = {};
  EXPECT_THROW(plan_simplify(sphere, o), ParameterError);
  o = to(80);
  o.exact.similar = -1;
  EXPECT_THROW(plan_simplify(sphere, o), ParameterError);
  o = to(80);
  o.fast.geometric_weight = -0.5;
  EXPECT_THROW(plan_simplify(sphere, o), ParameterError);
  EXPECT_THROW(plan_simplify(test::moebius_strip(), to(4)), InputError);
}

TEST(Plan, ResultCarriesThePlanThatRan) {
  const Mesh sphere = test::icosphere(3);  // 642 vertices: 2 partitions, then the global stage
  const SimplifyOptions o = to(150, 2);
  const SimplifyPlan plan = plan_simplify(sphere, o);
  ASSERT_EQ(plan.levels.size(), 2u);
  const SimplifyResult r = simplify(sphere, o);
  ASSERT_TRUE(r.reached_target) << r.message;
  EXPECT_EQ(r.plan.partitions, plan.partitions);
  EXPECT_EQ(r.plan.global_k, r.global_k);
  EXPECT_EQ(r.plan.k, r.k);
  ASSERT_EQ(r.levels.size(), plan.levels.size());
  for (size_t i = 0; i < r.levels.size(); ++i) {
    EXPECT_EQ(r.levels[i].k, plan.levels[i].k) << i;
    EXPECT_EQ(r.levels[i].target, plan.levels[i].target) << i;
    EXPECT_EQ(r.levels[i].global, plan.levels[i].global) << i;
    EXPECT_EQ(r.levels[i].partitions, plan.levels[i].partitions) << i;  // one component
  }
}

}  // namespace
}  // namespace specsimp
