// SPDX-License-Identifier: GPL-3.0-or-later
// Landmarks kept (SimplifyOptions::keep): EditMesh's locks, every method keeping its
// landmarks in place with their rows of P, and the job mapping them through the repairs.
#include <specsimp/edit_mesh.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/job.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "test_meshes.h"

using namespace specsimp;

namespace {

/// `count` distinct vertices of [0, n), the same on every platform (mt19937's raw
/// outputs are standard; its distributions are not).
std::vector<Index> landmarks(Index n, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Index> out;
  while (static_cast<int>(out.size()) < count) {
    const Index v = static_cast<Index>(rng() % static_cast<unsigned>(n));
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  }
  return out;
}

/// Every landmark is in the output at exactly its input position, its row of P is e_i,
/// and kept[i] names it.
void expect_kept(const Mesh& input, const std::vector<Index>& keep, const SimplifyResult& r) {
  ASSERT_EQ(r.kept.size(), keep.size());
  const Eigen::SparseMatrix<double, Eigen::RowMajor> P = r.P;
  for (size_t i = 0; i < keep.size(); ++i) {
    const Index out = r.kept[i], in = keep[i];
    ASSERT_GE(out, 0);
    ASSERT_LT(out, r.mesh.num_vertices());
    EXPECT_TRUE(r.mesh.V.row(out) == input.V.row(in)) << "landmark " << in << " moved";
    ASSERT_EQ(P.row(out).nonZeros(), 1) << "landmark " << in;
    EXPECT_EQ(P.coeff(out, in), 1.0) << "landmark " << in;
  }
}

SimplifyResult run(const Mesh& mesh, SimplifyMethod method, Index target,
                   const std::vector<Index>& keep) {
  SimplifyOptions o;
  o.method = method;
  o.target_vertices = target;
  o.keep = keep;
  return simplify(mesh, o);
}

/// An interior vertex (0) in a star-shaped disk of 6 spikes (boundary vertices at radius
/// 1 and 0.05 in turn): moving it onto any boundary vertex folds a triangle over.
Mesh spiky_disk() {
  Mesh m = test::vertex_onering(12);
  for (Index v = 1; v < m.num_vertices(); ++v) {
    const double r = v % 2 ? 1.0 : 0.05;
    const double a = std::atan2(m.V(v, 1), m.V(v, 0));
    m.V.row(v) << r * std::cos(a), r * std::sin(a), 0.0;
  }
  return m;
}

}  // namespace

TEST(Keep, EditMeshNeverRemovesOrMovesALockedVertex) {
  EditMesh mesh(test::icosphere(1));
  const Index v = 0;
  mesh.set_locked(v);
  EXPECT_TRUE(mesh.locked(v));
  const std::vector<Index> ring = mesh.neighbors(v);
  ASSERT_FALSE(ring.empty());
  const Index w = ring.front();
  EXPECT_FALSE(mesh.locked(w));
  for (double alpha : {0.0, 0.5, 1.0}) {
    EXPECT_EQ(mesh.check_collapse(w, v, alpha), CollapseCheck::Locked) << "removes it";
    EXPECT_EQ(mesh.check_topology(w, v), CollapseCheck::Locked);
  }
  EXPECT_EQ(mesh.check_collapse(v, w, 0.5), CollapseCheck::Locked) << "moves it";
  EXPECT_EQ(mesh.check_collapse(v, w, 1.0), CollapseCheck::Locked);
  EXPECT_EQ(mesh.check_collapse(v, w, 0.0), CollapseCheck::Legal);
  EXPECT_STREQ(to_string(CollapseCheck::Locked), "locked vertex");
  EXPECT_FALSE(mesh.try_collapse(w, v, 0.5));
  EXPECT_THROW(mesh.collapse(w, v, 0.5), Error);  // asserted even unchecked

  // The legal orientation: the locked end survives in place.
  Index u = w, x = v;
  double alpha = 0.5;
  ASSERT_TRUE(mesh.orient_for_locks(u, x, alpha));
  EXPECT_EQ(u, v);
  EXPECT_EQ(x, w);
  EXPECT_EQ(alpha, 0.0);
  Index a = ring[1], b = ring[2];
  alpha = 0.5;
  ASSERT_TRUE(mesh.orient_for_locks(a, b, alpha));  // neither locked: unchanged
  EXPECT_EQ(a, ring[1]);
  EXPECT_EQ(alpha, 0.5);
  mesh.set_locked(w);
  u = v, x = w;
  EXPECT_FALSE(mesh.orient_for_locks(u, x, alpha));  // both locked: no collapse
}

TEST(Keep, CollapsesIntoALockedVertexKeepItsRowOfP) {
  const Mesh input = test::icosphere(2);
  EditMesh mesh(input);
  ProjectionTracker tracker(input.num_vertices());
  const Index v = 5;
  mesh.set_locked(v);
  const Eigen::Vector3d p = mesh.position(v);
  int collapses = 0;
  for (int round = 0; round < 3; ++round)
    for (Index w : mesh.neighbors(v)) {
      Index u = w, x = v;
      double alpha = 0.5;
      ASSERT_TRUE(mesh.orient_for_locks(u, x, alpha));
      if (mesh.check_collapse(u, x, alpha) != CollapseCheck::Legal) continue;
      tracker.apply(mesh.collapse(u, x, alpha));
      ++collapses;
      break;
    }
  ASSERT_GT(collapses, 1);
  EXPECT_TRUE(mesh.position(v) == p);
  ASSERT_EQ(tracker.row(v).size(), 1u);
  EXPECT_EQ(tracker.row(v)[0].first, v);
  EXPECT_EQ(tracker.row(v)[0].second, 1.0);
  std::string why;
  EXPECT_TRUE(mesh.validate(&why)) << why;
}

TEST(Keep, EveryMethodKeepsItsLandmarks) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));  // 642 vertices
  const Mesh small = test::icosphere(2);                         // 162, for the exact engine
  for (SimplifyMethod m : {SimplifyMethod::Fast, SimplifyMethod::Exact, SimplifyMethod::Qem,
                           SimplifyMethod::Lowpass, SimplifyMethod::Uniform}) {
    SCOPED_TRACE(method_name(m));
    const Mesh& input = m == SimplifyMethod::Exact ? small : sphere;
    const Index target = m == SimplifyMethod::Exact ? 60 : 200;
    const std::vector<Index> keep = landmarks(input.num_vertices(), 20, 7);
    const SimplifyResult r = run(input, m, target, keep);
    ASSERT_TRUE(r.reached_target) << r.message;
    EXPECT_EQ(r.mesh.num_vertices(), target);
    expect_kept(input, keep, r);
    std::string why;
    EXPECT_TRUE(EditMesh(r.mesh).validate(&why)) << why;
  }
}

TEST(Keep, PartitionsWithManyLandmarksInOnePiece) {
  // The fast engine on 4 partitions and the global stage, 50 landmarks around one
  // vertex (most of one piece's vertices near there are locked), and a scaled input
  // (simplify() works at a power-of-two scale and scales back exactly).
  Mesh bunny = read_mesh(test::data_path("bunny.off"));  // 3,485 vertices
  bunny.V *= 1e3;
  std::vector<std::pair<double, Index>> by_distance;
  for (Index v = 0; v < bunny.num_vertices(); ++v)
    by_distance.emplace_back((bunny.V.row(v) - bunny.V.row(0)).squaredNorm(), v);
  std::sort(by_distance.begin(), by_distance.end());
  std::vector<Index> keep;
  for (int i = 0; i < 50; ++i) keep.push_back(by_distance[static_cast<size_t>(i)].second);
  SimplifyOptions o;
  o.target_vertices = 400;
  o.partitions = 4;
  o.keep = keep;
  const SimplifyResult r = simplify(bunny, o);
  ASSERT_TRUE(r.reached_target) << r.message;
  EXPECT_GT(r.plan.partitions, 1);
  expect_kept(bunny, keep, r);
}

TEST(Keep, SeveralComponentsKeepTheirLandmarksInPlace) {
  // The fast engine rescales components to keep their area shares, but not one with a
  // landmark. Three spheres: landmarks on the largest (which never moves) and on the
  // smallest.
  Mesh mesh;
  const Mesh parts[] = {test::icosphere(3, 2.0), test::icosphere(3), test::icosphere(2, 0.5)};
  Index nv = 0, nf = 0;
  for (const Mesh& p : parts) nv += p.num_vertices(), nf += p.num_faces();
  mesh.V.resize(nv, 3);
  mesh.F.resize(nf, 3);
  Index v0 = 0, f0 = 0;
  for (int i = 0; i < 3; ++i) {
    mesh.V.middleRows(v0, parts[i].num_vertices()) =
        parts[i].V.rowwise() + Eigen::RowVector3d(5.0 * i, 0, 0);
    mesh.F.middleRows(f0, parts[i].num_faces()) = parts[i].F.array() + v0;
    v0 += parts[i].num_vertices();
    f0 += parts[i].num_faces();
  }
  std::vector<Index> keep = landmarks(parts[0].num_vertices(), 10, 11);
  for (Index v : landmarks(parts[2].num_vertices(), 10, 12))
    keep.push_back(v0 - parts[2].num_vertices() + v);
  const SimplifyResult r = run(mesh, SimplifyMethod::Fast, nv / 4, keep);
  ASSERT_TRUE(r.reached_target) << r.message;
  expect_kept(mesh, keep, r);
}

TEST(Keep, RepeatsAreKeptOnceAndListedEachTime) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  const std::vector<Index> keep = {3, 100, 3, 641};
  const SimplifyResult r = run(sphere, SimplifyMethod::Uniform, 100, keep);
  ASSERT_TRUE(r.reached_target) << r.message;
  expect_kept(sphere, keep, r);
  EXPECT_EQ(r.kept[0], r.kept[2]);
}

TEST(Keep, BadLandmarksAreParameterErrors) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  for (const std::vector<Index>& keep : {std::vector<Index>{642}, std::vector<Index>{-1}}) {
    try {
      run(sphere, SimplifyMethod::Fast, 100, keep);
      ADD_FAILURE() << "accepted";
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find("out of range [0, 642)"), std::string::npos) << e.what();
    }
  }
  // More landmarks than the target (repeats count once).
  std::vector<Index> keep = landmarks(sphere.num_vertices(), 11, 3);
  EXPECT_THROW(run(sphere, SimplifyMethod::Fast, 10, keep), ParameterError);
  keep.pop_back();
  keep.push_back(keep.front());
  EXPECT_NO_THROW(run(sphere, SimplifyMethod::Uniform, 10, keep));
}

TEST(Keep, TargetTheLocksMakeUnreachableEndsWithAMessage) {
  const Mesh disk = spiky_disk();
  std::vector<Index> boundary;
  for (Index v = 1; v < disk.num_vertices(); ++v) boundary.push_back(v);
  for (SimplifyMethod m : {SimplifyMethod::Uniform, SimplifyMethod::Qem}) {
    SCOPED_TRACE(method_name(m));
    const SimplifyResult r = run(disk, m, 12, boundary);
    EXPECT_FALSE(r.reached_target);
    EXPECT_EQ(r.mesh.num_vertices(), 13);
    EXPECT_NE(r.message.find("kept vertex"), std::string::npos) << r.message;
    expect_kept(disk, boundary, r);
  }
}

TEST(Keep, TheJobMapsLandmarksThroughTheRepairs) {
  // An unreferenced vertex first: the repairs drop it, and every index after it moves.
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  Mesh input;
  input.V.resize(sphere.num_vertices() + 1, 3);
  input.V.row(0) << 9, 9, 9;
  input.V.bottomRows(sphere.num_vertices()) = sphere.V;
  input.F = sphere.F.array() + 1;
  SimplifyJobOptions job;
  job.evaluate = false;
  job.simplify.method = SimplifyMethod::Uniform;
  job.simplify.target_vertices = 200;
  job.simplify.keep = {1, 50, 642};
  const SimplifyJobResult r = run_simplify_job(input, job);
  ASSERT_TRUE(r.result.reached_target) << r.result.message;
  ASSERT_EQ(r.result.kept.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const Index given = job.simplify.keep[i];
    EXPECT_TRUE(r.result.mesh.V.row(r.result.kept[i]) == input.V.row(given));
    EXPECT_EQ(r.result.P.coeff(r.result.kept[i], given - 1), 1.0);  // P's columns: prepared
  }
  const nlohmann::json report = nlohmann::json::parse(simplify_report_json(r, job, {}));
  EXPECT_EQ(
      report.at("kept"),
      nlohmann::json({{1, r.result.kept[0]}, {50, r.result.kept[1]}, {642, r.result.kept[2]}}));
  job.simplify.keep = {0};  // the dropped vertex
  try {
    run_simplify_job(input, job);
    ADD_FAILURE() << "accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 0 is in no face"), std::string::npos) << e.what();
  }
  job.simplify.keep = {643};
  EXPECT_THROW(run_simplify_job(input, job), ParameterError);
}
