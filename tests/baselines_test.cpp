// SPDX-License-Identifier: GPL-3.0-or-later
// The comparison methods (issue 4): qem, lowpass and uniform through simplify().
#include <specsimp/edit_mesh.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/metrics.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>

#include "test_meshes.h"

using namespace specsimp;

namespace {

const SimplifyMethod kBaselines[] = {SimplifyMethod::Qem, SimplifyMethod::Lowpass,
                                     SimplifyMethod::Uniform};

SimplifyResult run(const Mesh& mesh, SimplifyMethod method, Index target) {
  SimplifyOptions o;
  o.method = method;
  o.target_vertices = target;
  return simplify(mesh, o);
}

/// Exact target, valid connectivity, P row-stochastic with nonnegative weights.
void expect_sound(const SimplifyResult& r, Index target, const char* method) {
  SCOPED_TRACE(method);
  ASSERT_TRUE(r.reached_target) << r.message;
  EXPECT_EQ(r.mesh.num_vertices(), target);
  std::string why;
  EXPECT_TRUE(EditMesh(r.mesh).validate(&why)) << why;
  ASSERT_EQ(r.P.rows(), target);
  const Eigen::VectorXd sums = r.P * Eigen::VectorXd::Ones(r.P.cols());
  EXPECT_LT((sums.array() - 1).abs().maxCoeff(), 1e-12);
  for (int c = 0; c < r.P.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(r.P, c); it; ++it)
      EXPECT_GE(it.value(), 0.0);
}

}  // namespace

TEST(Baselines, MethodNamesRoundTrip) {
  for (SimplifyMethod m : {SimplifyMethod::Fast, SimplifyMethod::Exact, SimplifyMethod::Qem,
                           SimplifyMethod::Lowpass, SimplifyMethod::Uniform})
    EXPECT_EQ(method_from_name(method_name(m)), m);
  EXPECT_THROW(method_from_name("qslim"), ParameterError);
}

TEST(Baselines, TheMethodsTableDrivesTheDefaults) {
  const auto& table = simplify_methods();
  ASSERT_EQ(table.size(), 5u);
  EXPECT_EQ(table.front().method, SimplifyOptions{}.method);  // the default first
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));  // 642 vertices
  for (const MethodInfo& m : table) {
    EXPECT_EQ(&method_info(m.method), &m);
    SimplifyOptions o;
    o.method = m.method;
    o.target_vertices = 300;
    if (m.method == SimplifyMethod::Exact) o.target_vertices = 600;  // seconds, not minutes
    const SimplifyResult r = simplify(sphere, o);
    EXPECT_EQ(r.k, m.default_k) << m.name;  // 0 (none) for qem and uniform
  }
}

TEST(Baselines, NoOutputFaceFoldsAgainstTheInputSurface) {
  // Legality rule 5 (CGAL filter for qem): bunny -> 600 had 1 (qem) and 4 (uniform)
  // faces facing against the input without it.
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  for (SimplifyMethod m : kBaselines) {
    const SimplifyResult r = run(bunny, m, 600);
    expect_sound(r, 600, method_name(m));
    EXPECT_EQ(test::count_folded_faces(bunny, r.mesh), 0) << method_name(m);
  }
}

TEST(Baselines, BunnyOutputsAreValidAndMeaningful) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  EvaluationOptions eo;
  eo.k_eval = 30;
  for (SimplifyMethod m : kBaselines) {
    const SimplifyResult r = run(bunny, m, 800);
    expect_sound(r, 800, method_name(m));
    EXPECT_EQ(mesh_stats(r.mesh).euler_characteristic, mesh_stats(bunny).euler_characteristic);
    // Every baseline keeps the low spectrum roughly (a broken P or placement does not).
    const SpectralEvaluation e = evaluate_spectral(bunny, r.mesh, r.P, eo);
    EXPECT_LT(e.eig_rel_err_first, 0.1) << method_name(m);
    EXPECT_LT(e.CD, 3.0) << method_name(m);
  }
}

TEST(Baselines, KeepBoundaryLoopsOnCamelhead) {
  const Mesh camel = read_mesh(test::data_path("camelhead.off"));
  for (SimplifyMethod m : kBaselines) {
    const SimplifyResult r = run(camel, m, 2000);
    expect_sound(r, 2000, method_name(m));
    const MeshStats s = mesh_stats(r.mesh);
    EXPECT_EQ(s.boundary_loops, 1) << method_name(m);
    EXPECT_EQ(s.euler_characteristic, 1) << method_name(m);
  }
}

TEST(Baselines, KeepComponents) {
  const Mesh m = read_mesh(test::data_path("multiple_objects.off"));
  const Index components = mesh_stats(m).components;
  for (SimplifyMethod method : {SimplifyMethod::Qem, SimplifyMethod::Uniform}) {
    const SimplifyResult r = run(m, method, 40);
    expect_sound(r, 40, method_name(method));
    EXPECT_EQ(mesh_stats(r.mesh).components, components) << method_name(method);
  }
  // lowpass needs k < #vertices: k = 15 with 40 vertices left is fine.
  const SimplifyResult r = run(m, SimplifyMethod::Lowpass, 40);
  expect_sound(r, 40, "lowpass");
  EXPECT_EQ(mesh_stats(r.mesh).components, components);
}

TEST(Baselines, Deterministic) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  for (SimplifyMethod m : kBaselines) {
    const SimplifyResult a = run(bunny, m, 1200), b = run(bunny, m, 1200);
    EXPECT_EQ(a.mesh.V, b.mesh.V) << method_name(m);
    EXPECT_EQ(a.mesh.F, b.mesh.F) << method_name(m);
  }
}
