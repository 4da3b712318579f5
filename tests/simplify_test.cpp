// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/edit_mesh.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/metrics.h>
#include <specsimp/partition.h>
#include <specsimp/projection.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>

#include <limits>

#include "../src/simplify/fast/fast_piece.h"
#include "../src/simplify/piece_work.h"
#include "test_meshes.h"

using namespace specsimp;

namespace {

void expect_valid(const Mesh& m) {
  EditMesh e(m);
  std::string why;
  EXPECT_TRUE(e.validate(&why)) << why;
}

/// Runs with 1, 2 and 3 threads; the outputs must be identical (§3.1.4 batches; with
/// more than one thread, the threads without a partition left help the others' estimates,
/// and 3 threads on this 2-core machine also oversubscribe it).
void expect_thread_independent(const Mesh& mesh, SimplifyOptions o) {
  o.threads = 1;
  const SimplifyResult a = simplify(mesh, o);
  ASSERT_TRUE(a.reached_target) << a.message;
  expect_valid(a.mesh);
  for (int threads : {2, 3}) {
    o.threads = threads;
    const SimplifyResult b = simplify(mesh, o);
    EXPECT_EQ(a.mesh.V, b.mesh.V) << threads << " threads";
    EXPECT_EQ(a.mesh.F, b.mesh.F) << threads << " threads";
    EXPECT_EQ((a.P - b.P).norm(), 0.0) << threads << " threads";
  }
}

/// The spectral method must preserve eigenvalues better than collapsing the same
/// number of shortest edges at their midpoints (a broken cost or estimate fails this).
/// Neither output folds against the input surface (legality rule 5).
void expect_beats_shortest_edge(const Mesh& mesh, const SimplifyOptions& o) {
  const SimplifyResult r = simplify(mesh, o);
  ASSERT_TRUE(r.reached_target) << r.message;
  SimplifyOptions uniform;  // shortest edge first, midpoint
  uniform.method = SimplifyMethod::Uniform;
  uniform.target_vertices = o.target_vertices;
  const SimplifyResult base = simplify(mesh, uniform);
  ASSERT_EQ(base.mesh.num_vertices(), o.target_vertices);
  EvaluationOptions eo;
  eo.k_eval = 30;
  const SpectralEvaluation e = evaluate_spectral(mesh, r.mesh, r.P, eo);
  const SpectralEvaluation eb = evaluate_spectral(mesh, base.mesh, base.P, eo);
  EXPECT_LT(e.eig_rel_err_first, eb.eig_rel_err_first);
  EXPECT_LT(e.levd, eb.levd);
  expect_valid(r.mesh);
  EXPECT_EQ(test::count_folded_faces(mesh, r.mesh), 0);
  EXPECT_EQ(test::count_folded_faces(mesh, base.mesh), 0);
}

Index total_collapses(const SimplifyResult& r) {
  Index c = 0;
  for (const auto& l : r.levels) c += l.vertices_before - l.vertices_after;
  return c;
}

}  // namespace

TEST(Simplify, SameOutputForAnyThreadCount) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  SimplifyOptions o;
  o.target_vertices = 260;
  o.k = 10;
  o.partitions = 6;
  expect_thread_independent(sphere, o);
}

TEST(Simplify, SameOutputForAnyThreadCountWithTheGeometricTerm) {
  // Four partitions: the interior-only passes merge the vertex quadrics of several
  // partitions at once, then the global stage reads them.
  SimplifyOptions o;
  o.target_vertices = 500;
  o.partitions = 4;
  o.fast.geometric_weight = 300;
  expect_thread_independent(read_mesh(test::data_path("bunny.off")), o);
}

TEST(Simplify, TakingTurnsAtRefreshesChangesNoCollapse) {
  // Three partitions on two threads: each piece leaves its thread at every refresh of
  // its eigenbasis (FastOptions::take_turns) and starts again with that refresh; the
  // output is the one of pieces run to their end in one go.
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  SimplifyOptions o;
  o.target_vertices = 600;
  o.partitions = 3;
  o.threads = 2;
  SimplifyResult r[2];
  for (bool turns : {false, true}) {
    o.fast.take_turns = turns;
    r[turns] = simplify(bunny, o);
  }
  ASSERT_GE(r[1].levels.size(), 1u);
  // Refreshes inside the level's passes (more eigensolves than pieces and passes), so
  // pieces did yield.
  EXPECT_GT(r[1].levels.front().eigensolves, 3 * 2);
  EXPECT_EQ(r[0].eigensolves, r[1].eigensolves);
  EXPECT_EQ(r[0].mesh.V, r[1].mesh.V);
  EXPECT_EQ(r[0].mesh.F, r[1].mesh.F);
  EXPECT_EQ((r[0].P - r[1].P).norm(), 0.0);
}

TEST(Simplify, StrongReductionOfALargeInputEndsOnTheWholeMesh) {
  // A target of 1.5 % of one_partition_vertices on an input above it: the partitions
  // take it down to one_partition_vertices, one partition over the whole mesh (the
  // whole-mesh level, k) to half of that (3 x target is less), the final stage (2k) to
  // the target; the same output for any thread count.
  const Mesh grid = test::grid(125, 125);  // 15,876 vertices: 2 automatic partitions
  SimplifyOptions o;
  o.target_vertices = 75;
  o.k = 8;
  o.fast.one_partition_vertices = 5000;
  const SimplifyResult r = simplify(grid, o);
  ASSERT_TRUE(r.reached_target) << r.message;
  EXPECT_EQ(r.plan.whole_mesh_from, 5000);
  ASSERT_EQ(r.levels.size(), 3u);
  EXPECT_EQ(r.levels[0].partitions, 2);
  EXPECT_FALSE(r.levels[0].whole);
  EXPECT_EQ(r.levels[0].vertices_after, 5000);
  EXPECT_EQ(r.levels[1].partitions, 1);
  EXPECT_TRUE(r.levels[1].whole);
  EXPECT_EQ(r.levels[1].k, 8);
  EXPECT_EQ(r.levels[1].vertices_after, 2500);
  EXPECT_TRUE(r.levels[2].global);
  EXPECT_EQ(r.levels[2].k, 16);
  EXPECT_EQ(r.mesh.num_vertices(), 75);
  expect_thread_independent(grid, o);
}

TEST(Simplify, BudgetsAddUpAndOutputIsValid) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  SimplifyOptions o;
  o.target_vertices = 300;
  o.k = 8;
  o.partitions = 4;
  const SimplifyResult r = simplify(sphere, o);
  EXPECT_TRUE(r.reached_target) << r.message;
  EXPECT_EQ(r.mesh.num_vertices(), 300);
  EXPECT_EQ(total_collapses(r), 642 - 300);
  EXPECT_GT(r.eigensolves, 0);
  expect_valid(r.mesh);
  const Eigen::VectorXd sums = r.P * Eigen::VectorXd::Ones(r.P.cols());
  EXPECT_LT((sums.array() - 1).abs().maxCoeff(), 1e-12);
  EXPECT_EQ(mesh_stats(r.mesh).euler_characteristic, 2);
}

TEST(Simplify, HierarchyReachesTargetBelowThreeKP) {
  // 3k * p = 3 * 6 * 16 = 288 > 200: needs more than one level.
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  SimplifyOptions o;
  o.target_vertices = 200;
  o.k = 6;
  o.partitions = 16;
  o.exact.similar = 4;
  o.exact.candidates = 20;
  const SimplifyResult r = simplify(sphere, o);
  EXPECT_TRUE(r.reached_target) << r.message;
  EXPECT_EQ(r.mesh.num_vertices(), 200);
  ASSERT_GE(r.levels.size(), 2u);
  EXPECT_EQ(r.levels.front().partitions, 16);
  EXPECT_GT(r.levels.front().target, 200);
  for (size_t i = 1; i < r.levels.size(); ++i)
    EXPECT_LT(r.levels[i].partitions, r.levels[i - 1].partitions);
  // No partition went below 3k at the first level.
  EXPECT_GE(r.levels.front().vertices_after, 16 * 18);
  expect_valid(r.mesh);
}

TEST(Simplify, KeepsBoundaryLoopsOnCamelhead) {
  const Mesh camel = read_mesh(test::data_path("camelhead.off"));
  SimplifyOptions o;
  o.target_vertices = 9000;
  o.k = 4;
  o.vertices_per_partition = 80;
  o.exact.similar = 4;
  o.exact.candidates = 16;
  const SimplifyResult r = simplify(camel, o);
  EXPECT_TRUE(r.reached_target) << r.message;
  expect_valid(r.mesh);
  const MeshStats s = mesh_stats(r.mesh);
  EXPECT_EQ(s.boundary_loops, 1);
  EXPECT_EQ(s.euler_characteristic, 1);
}

TEST(Simplify, KeepsComponents) {
  const Mesh m = read_mesh(test::data_path("multiple_objects.off"));
  SimplifyOptions o;
  o.target_vertices = 40;
  o.k = 2;
  o.partitions = 1;
  const SimplifyResult r = simplify(m, o);
  expect_valid(r.mesh);
  EXPECT_EQ(mesh_stats(r.mesh).components, 5);
  EXPECT_EQ(mesh_stats(r.mesh).euler_characteristic, 10);
  EXPECT_TRUE(r.reached_target) << r.message;
}

TEST(Simplify, FastBeatsShortestEdgeOnEigenvalues) {
  // Known weakness, not hidden here: on the highly symmetric sphere.obj the fast
  // engine does worse than this baseline (repeated eigenvalues; see docs/benchmarks.md).
  SimplifyOptions o;
  o.target_vertices = 1500;
  expect_beats_shortest_edge(read_mesh(test::data_path("bunny.off")), o);
}

TEST(Simplify, BadParameters) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  SimplifyOptions o;
  o.target_vertices = 642;
  EXPECT_THROW(simplify(sphere, o), ParameterError);
  o.target_vertices = 0;
  EXPECT_THROW(simplify(sphere, o), ParameterError);
  o.target_vertices = -5;
  EXPECT_THROW(simplify(sphere, o), ParameterError);
  o.target_vertices = 300;
  o.k = -1;
  EXPECT_THROW(simplify(sphere, o), ParameterError);
  o.k.reset();  // engine default
  o.fast.placements = {};
  EXPECT_THROW(simplify(sphere, o), ParameterError);
  o.fast.placements = {1.5};
  EXPECT_THROW(simplify(sphere, o), ParameterError);
}

TEST(SimplifyExact, SameOutputForAnyThreadCount) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  SimplifyOptions o;
  o.method = SimplifyMethod::Exact;
  o.target_vertices = 400;
  o.k = 8;
  o.partitions = 6;
  expect_thread_independent(sphere, o);
}

TEST(SimplifyExact, HierarchyAndComponents) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  SimplifyOptions o;
  o.method = SimplifyMethod::Exact;
  o.target_vertices = 200;
  o.k = 6;
  o.partitions = 16;
  const SimplifyResult r = simplify(sphere, o);
  EXPECT_TRUE(r.reached_target) << r.message;
  ASSERT_GE(r.levels.size(), 2u);
  EXPECT_EQ(total_collapses(r), 642 - 200);
  expect_valid(r.mesh);
  const Mesh m = read_mesh(test::data_path("multiple_objects.off"));
  o.target_vertices = 40;
  o.k = 2;
  o.partitions = 1;
  const SimplifyResult c = simplify(m, o);
  EXPECT_EQ(mesh_stats(c.mesh).components, 5);
  expect_valid(c.mesh);
}

TEST(SimplifyExact, BeatsShortestEdgeOnEigenvalues) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  SimplifyOptions o;
  o.method = SimplifyMethod::Exact;
  o.target_vertices = 400;
  o.k = 8;
  o.partitions = 4;
  expect_beats_shortest_edge(sphere, o);
}

// The fast engine's interior-only pass runs adjacent partitions side by side. That is
// safe only if it never writes what another partition reads: no vertex with a
// neighbour in another partition moves or dies, and no face with a vertex outside
// changes.
TEST(SimplifyFast, InteriorOnlyPassLeavesThePartitionBorderUntouched) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  EditMesh mesh(sphere);
  Graph g;
  g.xadj.push_back(0);
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    for (Index w : mesh.neighbors(v)) g.adjncy.push_back(w);
    g.xadj.push_back(static_cast<int>(g.adjncy.size()));
  }
  const std::vector<int> labels = partition_graph(g, 3);
  const EditMesh before = mesh;
  ProjectionTracker tracker(mesh.vertex_capacity());
  SimplifyOptions o;
  o.k = 8;
  detail::PieceWork w;
  w.id = 0;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)
    if (labels[v] == 0) w.vertices.push_back(v);
  for (Index f = 0; f < mesh.face_capacity(); ++f) {
    const auto& t = mesh.face(f);
    if (labels[t[0]] == 0 && labels[t[1]] == 0 && labels[t[2]] == 0) w.faces.push_back(f);
  }
  w.alive = static_cast<Index>(w.vertices.size());
  w.floor = 3 * *o.k;
  w.budget = w.alive;  // as many as it can
  detail::FastPieceState state;
  detail::FastRun how;
  how.interior_only = true;
  EXPECT_FALSE(detail::run_fast_piece(mesh, tracker, labels, o, w, state, how));
  EXPECT_GT(w.done, w.alive / 2);  // the interior was simplified
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    bool border = labels[v] != 0;
    for (Index x : before.neighbors(v)) border = border || labels[x] != 0;
    if (!border) continue;
    EXPECT_TRUE(mesh.vertex_alive(v)) << v;
    EXPECT_EQ(mesh.position(v), before.position(v)) << v;
  }
  for (Index f = 0; f < mesh.face_capacity(); ++f) {
    const auto& t = before.face(f);
    if (labels[t[0]] == 0 && labels[t[1]] == 0 && labels[t[2]] == 0) continue;
    EXPECT_TRUE(mesh.face_alive(f)) << f;
    EXPECT_EQ(mesh.face(f), t) << f;
  }
  std::string why;
  EXPECT_TRUE(mesh.validate(&why)) << why;
}
