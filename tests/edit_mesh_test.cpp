// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/edit_mesh.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/projection.h>

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "test_meshes.h"

using namespace specsimp;

namespace {

/// Open cylinder with three quads around (6 vertices): the ring edges (t0, t1) have a
/// common neighbour t2 that is not in a face with them.
Mesh open_triangular_prism() {
  Mesh m;
  m.V.resize(6, 3);
  for (int i = 0; i < 3; ++i) {
    const double a = 2 * M_PI * i / 3;
    m.V.row(i) << std::cos(a), std::sin(a), 1;
    m.V.row(i + 3) << std::cos(a), std::sin(a), 0;
  }
  m.F.resize(6, 3);
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    m.F.row(2 * i) << i, i + 3, j + 3;
    m.F.row(2 * i + 1) << i, j + 3, j;
  }
  return m;
}

Index count_boundary_loops_of(const EditMesh& m) { return count_boundary_loops(m.to_mesh()); }

/// A downward cone: apex 0 at z = -1, rim 1..6 on the unit circle at z = 0 (every
/// normal has a +z component). With `lid`, a separate triangle facing -z floats above
/// the rim (z = 0.3), wide enough to lie over the whole cone.
Mesh cone(bool lid) {
  Mesh m = test::vertex_onering(6);
  m.V(0, 2) = -1.0;
  if (!lid) return m;
  m.V.conservativeResize(10, 3);
  m.V.row(7) << 4, -3, 0.3;
  m.V.row(8) << -4, -3, 0.3;
  m.V.row(9) << 0, 4, 0.3;
  m.F.conservativeResize(7, 3);
  m.F.row(6) << 7, 8, 9;  // clockwise seen from above: normal -z
  return m;
}

}  // namespace

TEST(EditMesh, BoundaryRule) {
  // 2x1 grid: vertices 0..5, (1,0)=1 and (1,1)=4 are both on the boundary but the edge
  // between them is interior.
  EditMesh m(test::grid(2, 1));
  ASSERT_TRUE(m.is_edge(1, 4));
  EXPECT_FALSE(m.is_boundary_edge(1, 4));
  EXPECT_FALSE(m.boundary_rule_ok(1, 4));
  EXPECT_EQ(m.check_collapse(1, 4, 0.5), CollapseCheck::Boundary);
  // A boundary edge between boundary vertices is fine.
  EXPECT_TRUE(m.boundary_rule_ok(0, 1));
  // An interior vertex next to a boundary one is fine.
  EditMesh g(test::grid(2, 2));  // vertex 4 is interior
  EXPECT_FALSE(g.is_boundary_vertex(4));
  EXPECT_TRUE(g.boundary_rule_ok(4, 1));
}

TEST(EditMesh, LinkCondition) {
  EditMesh prism(open_triangular_prism());
  ASSERT_TRUE(prism.is_boundary_edge(0, 1));
  EXPECT_TRUE(prism.boundary_rule_ok(0, 1));
  EXPECT_FALSE(prism.link_condition_ok(0, 1));
  EXPECT_EQ(prism.check_collapse(0, 1, 0.5), CollapseCheck::Link);
  // Tetrahedron: collapsing would leave two faces glued back to back.
  EditMesh tet(test::tetrahedron());
  EXPECT_FALSE(tet.link_condition_ok(0, 1));
  // Icosahedron edges are legal.
  EditMesh ico(test::icosphere(0));
  EXPECT_TRUE(ico.link_condition_ok(0, 11));
  EXPECT_EQ(ico.check_collapse(0, 11, 0.5), CollapseCheck::Legal);
}

TEST(EditMesh, NormalFlip) {
  EditMesh m(test::vertex_onering(6));  // center 0, rim 1..6 in the z=0 plane
  const Eigen::Vector3d beyond(2.0, 1.5, 0.0);  // past the rim edge (1, 2)
  EXPECT_FALSE(m.normals_ok(0, 4, beyond));
  EXPECT_TRUE(m.normals_ok(0, 4, m.merged_position(0, 4, 0.5)));
  // Degenerate: put the merged vertex on the line through rim vertices 2 and 3.
  const Eigen::Vector3d on_line = m.position(2) + 2.0 * (m.position(2) - m.position(3));
  EXPECT_FALSE(m.normals_ok(0, 5, on_line));
}

TEST(EditMesh, DihedralThreshold) {
  EditMesh m(test::vertex_onering(6));  // flat: every dihedral angle is 0
  const Eigen::Vector3d raised(0.0, 0.0, 1.0);
  EXPECT_FALSE(m.dihedral_ok(0, 1, raised, 10.0));  // creates a ~50 degree fold
  EXPECT_TRUE(m.dihedral_ok(0, 1, raised, 170.0));
  EXPECT_TRUE(m.dihedral_ok(0, 1, m.merged_position(0, 1, 0.5), 10.0));  // stays flat
}

TEST(EditMesh, SurfaceFold) {
  // Apex 0 -> rim vertex 4: the four moved faces become flat at z = 0, their normals
  // stay +z (no flip against their own normal, before or in the input; no fold at the
  // merged vertex) but the input surface nearest to them is the lid, which faces -z.
  EditMesh m(cone(true));
  const Eigen::Vector3d p = m.merged_position(0, 4, 1.0);
  EXPECT_TRUE(m.normals_ok(0, 4, p));
  EXPECT_TRUE(m.dihedral_ok(0, 4, p, 150.0));
  EXPECT_FALSE(m.surface_ok(0, 4, p, 0.0));
  EXPECT_EQ(m.check_collapse(0, 4, 1.0), CollapseCheck::SurfaceFold);
  EXPECT_STREQ(to_string(CollapseCheck::SurfaceFold), "surface fold");
  CollapseCheck why = CollapseCheck::Legal;
  EXPECT_FALSE(m.try_collapse(0, 4, 1.0, {}, &why).has_value());
  EXPECT_EQ(why, CollapseCheck::SurfaceFold);
  // The option off restores the old rules.
  LegalityOptions off;
  off.check_input_surface = false;
  EXPECT_EQ(m.check_collapse(0, 4, 1.0, off), CollapseCheck::Legal);
  // Without the lid the nearest input is the cone itself: the same collapse is legal.
  EditMesh alone(cone(false));
  EXPECT_TRUE(alone.surface_ok(0, 4, p, 0.0));
  EXPECT_EQ(alone.check_collapse(0, 4, 1.0), CollapseCheck::Legal);
}

TEST(EditMesh, SurfaceCheckMeasuresTheInputThroughCollapsesCopiesAndUndo) {
  EditMesh m(cone(true));
  const auto rec = m.try_collapse(0, 4, 0.5);  // half-way: the cone stays nearest
  ASSERT_TRUE(rec.has_value());
  const EditMesh copy = m;  // shares the input surface
  EXPECT_EQ(&copy.input_surface(), &m.input_surface());
  for (Index w : m.neighbors(0))
    for (double alpha : {0.0, 0.5, 1.0})
      EXPECT_EQ(copy.check_collapse(0, w, alpha), m.check_collapse(0, w, alpha));
  m.undo(*rec);
  EXPECT_EQ(m.check_collapse(0, 4, 1.0), CollapseCheck::SurfaceFold);
  EXPECT_EQ(m.check_collapse(0, 4, 0.5), CollapseCheck::Legal);
}

TEST(EditMesh, CollapseAndUndoSmall) {
  const Mesh original = test::icosphere(1);
  EditMesh m(original);
  const Index u = original.F(0, 0), v = original.F(0, 1);
  const auto rec = m.try_collapse(u, v, 0.5);
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->removed_faces.size(), 2u);
  EXPECT_FALSE(m.vertex_alive(v));
  EXPECT_EQ(m.count_alive_vertices(), original.num_vertices() - 1);
  std::string why;
  EXPECT_TRUE(m.validate(&why)) << why;
  m.undo(*rec);
  EXPECT_TRUE(m.validate(&why)) << why;
  const Mesh back = m.to_mesh();
  EXPECT_EQ(back.V, original.V);
  EXPECT_EQ(back.F, original.F);
}

TEST(EditMesh, ValidateCatchesCorruption) {
  // A non-manifold input is refused up front.
  Mesh bad;
  bad.V.resize(5, 3);
  bad.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  bad.F.resize(3, 3);
  bad.F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  try {
    EditMesh e(bad);
    ADD_FAILURE() << "non-manifold input accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "non-manifold edge (0, 1) has more than two faces");
  }
  // Inconsistent orientation is caught by validate().
  Mesh flipped = test::grid(1, 1);
  flipped.F.row(1) << 0, 2, 3;
  EditMesh f(flipped);
  std::string why;
  EXPECT_FALSE(f.validate(&why));
  EXPECT_NE(why.find("orient"), std::string::npos);
}

TEST(EditMesh, RandomCollapsesOnBunnyKeepInvariants) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  const MeshStats before = mesh_stats(bunny);
  EditMesh m(bunny);
  ProjectionTracker tracker(bunny.num_vertices());
  std::mt19937 rng(12345);
  std::vector<CollapseRecord> history;
  Index alive = bunny.num_vertices();
  std::string why;
  int attempts = 0;
  while (alive > 300 && attempts < 2000000) {
    ++attempts;
    const Index f = std::uniform_int_distribution<Index>(0, m.face_capacity() - 1)(rng);
    if (!m.face_alive(f)) continue;
    const int c = std::uniform_int_distribution<int>(0, 2)(rng);
    const Index u = m.face(f)[c], v = m.face(f)[(c + 1) % 3];
    const double alpha = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    auto rec = m.try_collapse(u, v, alpha);
    if (!rec) continue;
    tracker.apply(*rec);
    history.push_back(std::move(*rec));
    --alive;
    ASSERT_TRUE(m.validate(&why)) << "after collapse " << history.size() << ": " << why;
  }
  ASSERT_EQ(m.count_alive_vertices(), 300);
  std::vector<Index> old_to_new;
  const Mesh coarse = m.to_mesh(&old_to_new);
  const MeshStats after = mesh_stats(coarse);
  EXPECT_EQ(after.euler_characteristic, before.euler_characteristic);
  EXPECT_EQ(after.boundary_loops, before.boundary_loops);
  EXPECT_EQ(after.components, before.components);
  EXPECT_TRUE(after.manifold);
  // P rows sum to 1, P is coarse x fine, and P reproduces midpoint-style positions
  // only approximately (alpha varies), but every weight is in [0, 1].
  const Eigen::SparseMatrix<double> P = tracker.matrix(old_to_new);
  ASSERT_EQ(P.rows(), 300);
  ASSERT_EQ(P.cols(), bunny.num_vertices());
  const Eigen::VectorXd row_sums = P * Eigen::VectorXd::Ones(P.cols());
  EXPECT_LT((row_sums.array() - 1.0).abs().maxCoeff(), 1e-12);
  for (int k = 0; k < P.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(P, k); it; ++it) {
      EXPECT_GE(it.value(), 0.0);
      EXPECT_LE(it.value(), 1.0);
    }
  // Every fine vertex contributes to exactly one coarse vertex: column sums are > 0.
  const Eigen::VectorXd col_sums = P.transpose() * Eigen::VectorXd::Ones(P.rows());
  EXPECT_GT(col_sums.minCoeff(), 0.0);
  // Undo everything in reverse: the original mesh comes back bit for bit.
  for (auto it = history.rbegin(); it != history.rend(); ++it) m.undo(*it);
  ASSERT_TRUE(m.validate(&why)) << why;
  const Mesh restored = m.to_mesh();
  EXPECT_EQ(restored.V, bunny.V);
  EXPECT_EQ(restored.F, bunny.F);
}

TEST(EditMesh, BoundaryLoopsKeptOnCamelhead) {
  const Mesh camel = read_mesh(test::data_path("camelhead.off"));
  EditMesh m(camel);
  std::mt19937 rng(7);
  Index alive = camel.num_vertices();
  int attempts = 0;
  while (alive > 2000 && attempts < 3000000) {
    ++attempts;
    const Index f = std::uniform_int_distribution<Index>(0, m.face_capacity() - 1)(rng);
    if (!m.face_alive(f)) continue;
    const Index u = m.face(f)[0], v = m.face(f)[1];
    if (m.try_collapse(u, v, 0.5)) --alive;
  }
  std::string why;
  EXPECT_TRUE(m.validate(&why)) << why;
  EXPECT_EQ(count_boundary_loops_of(m), 1);
  EXPECT_EQ(mesh_stats(m.to_mesh()).euler_characteristic, 1);
}

TEST(EditMesh, TopologyAndPlacementChecksSplitCheckCollapse) {
  // check_collapse == check_topology, then check_placement: on every directed edge of
  // a partly collapsed bunny (so that some collapses break each rule), three placements.
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  EditMesh m(bunny);
  std::mt19937 rng(7);
  Index alive = bunny.num_vertices();
  while (alive > 400) {
    const Index f = std::uniform_int_distribution<Index>(0, m.face_capacity() - 1)(rng);
    if (!m.face_alive(f)) continue;
    if (m.try_collapse(m.face(f)[0], m.face(f)[1], 0.5)) --alive;
  }
  LegalityOptions options;
  options.max_dihedral_degrees = 60.0;
  std::map<CollapseCheck, int> seen;
  for (Index u = 0; u < m.vertex_capacity(); ++u) {
    if (!m.vertex_alive(u)) continue;
    for (Index v : m.neighbors(u))
      for (double alpha : {0.0, 0.5, 1.0}) {
        const CollapseCheck whole = m.check_collapse(u, v, alpha, options);
        const CollapseCheck topology = m.check_topology(u, v, options);
        const CollapseCheck split =
            topology == CollapseCheck::Legal ? m.check_placement(u, v, alpha, options) : topology;
        ASSERT_EQ(whole, split) << u << " " << v << " " << alpha;
        ++seen[whole];
      }
  }
  EXPECT_GT(seen[CollapseCheck::Legal], 0);
  EXPECT_GT(seen[CollapseCheck::Link], 0);
  EXPECT_GT(seen[CollapseCheck::Dihedral] + seen[CollapseCheck::NormalFlip], 0);
}

/// collapse_at() puts the merged vertex at the given point (off the edge) and records
/// the alpha it was given; check_placement_at() judges that point; undo restores all.
TEST(EditMesh, CollapseAtAPointOffTheEdge) {
  const Mesh original = test::icosphere(1);
  EditMesh m(original);
  const Index u = original.F(0, 0), v = original.F(0, 1);
  const Eigen::Vector3d mid = m.merged_position(u, v, 0.5);
  const Eigen::Vector3d out = 1.05 * mid;  // just outside the chord
  ASSERT_EQ(m.check_topology(u, v), CollapseCheck::Legal);
  EXPECT_EQ(m.check_placement_at(u, v, 0.5, out), CollapseCheck::Legal);
  // Far through the sphere, the faces around u flip.
  EXPECT_EQ(m.check_placement_at(u, v, 0.5, -mid), CollapseCheck::NormalFlip);
  const CollapseRecord rec = m.collapse_at(u, v, 0.5, out);
  EXPECT_EQ(rec.alpha, 0.5);
  EXPECT_EQ(m.position(u), out);
  std::string why;
  EXPECT_TRUE(m.validate(&why)) << why;
  m.undo(rec);
  const Mesh back = m.to_mesh();
  EXPECT_EQ(back.V, original.V);
  EXPECT_EQ(back.F, original.F);
}
