// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of repair_mesh() (include/specsimp/mesh.h) on tiny hand-made meshes.
#include <specsimp/edit_mesh.h>
#include <specsimp/errors.h>
#include <specsimp/mesh.h>
#include <specsimp/repair.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_meshes.h"

namespace specsimp {
namespace {

Mesh make(std::initializer_list<std::array<double, 3>> V, std::initializer_list<std::array<int, 3>> F) {
  Mesh m;
  m.V.resize(static_cast<Index>(V.size()), 3);
  m.F.resize(static_cast<Index>(F.size()), 3);
  Index i = 0;
  for (const auto& p : V) m.V.row(i++) << p[0], p[1], p[2];
  i = 0;
  for (const auto& t : F) m.F.row(i++) << t[0], t[1], t[2];
  return m;
}

bool valid_kernel(const Mesh& m) {
  std::string why;
  const bool ok = EditMesh(m).validate(&why);
  EXPECT_TRUE(ok) << why;
  return ok;
}

TEST(Repair, NonOrientableChoiceNamesRoundTrip) {
  for (NonOrientable c : {NonOrientable::Refuse, NonOrientable::Cut, NonOrientable::Drop})
    EXPECT_EQ(non_orientable_from_name(non_orientable_name(c)), c);
  EXPECT_STREQ(non_orientable_name(NonOrientable::Cut), "cut");
  EXPECT_THROW(non_orientable_from_name("glue"), ParameterError);
}

TEST(Repair, CleanMeshIsUntouched) {
  Mesh m = test::tetrahedron();
  const Mesh before = m;
  const RepairReport r = repair_mesh(m);
  EXPECT_FALSE(r.changed());
  EXPECT_EQ(r.summary(), "");
  EXPECT_TRUE(r.orientable);
  EXPECT_EQ(r.zero_area_faces, 0);
  EXPECT_EQ(m.V, before.V);
  EXPECT_EQ(m.F, before.F);
  EXPECT_EQ(r.old_to_new, (std::vector<Index>{0, 1, 2, 3}));
}

TEST(Repair, FaceRepeatingAVertexAndItsLoneVertexAreRemoved) {
  Mesh m = make({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}}, {{0, 1, 2}, {3, 3, 1}});
  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.degenerate_faces, 1);
  EXPECT_EQ(r.unreferenced_vertices, 1);
  EXPECT_EQ(m.num_vertices(), 3);
  EXPECT_EQ(m.num_faces(), 1);
  EXPECT_EQ(r.old_to_new, (std::vector<Index>{0, 1, 2, -1}));
  EXPECT_EQ(r.summary(), "removed 1 face that repeats a vertex, removed 1 unreferenced vertex");
}

TEST(Repair, CoincidentVerticesOfASplitQuadAreMerged) {
  // Two triangles of the unit square, each with its own copies of the diagonal's ends.
  Mesh m = make({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                {{0, 1, 2}, {3, 4, 5}});
  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.merged_vertices, 2);
  EXPECT_EQ(r.unreferenced_vertices, 2);
  EXPECT_EQ(r.unmerged_coincident, 0);
  ASSERT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(r.old_to_new, (std::vector<Index>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(m.F.row(1), Eigen::RowVector3i(0, 2, 3));
  const MeshStats s = mesh_stats(m);
  EXPECT_EQ(s.edges, 5);
  EXPECT_EQ(s.boundary_loops, 1);
  EXPECT_TRUE(s.manifold && s.oriented);
}

TEST(Repair, DuplicateFacesInEitherOrientationAreRemoved) {
  Mesh m = test::tetrahedron();
  const Index nf = m.num_faces();
  m.F.conservativeResize(nf + 2, 3);
  m.F.row(nf) = m.F.row(1);
  m.F.row(nf + 1) << m.F(2, 0), m.F(2, 2), m.F(2, 1);
  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.duplicate_faces, 2);
  EXPECT_EQ(r.flipped_faces, 0);
  EXPECT_EQ(m.F, test::tetrahedron().F);
}

TEST(Repair, InconsistentOrientationIsFlipped) {
  Mesh m = make({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 3, 2}});
  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.flipped_faces, 1);
  EXPECT_EQ(r.summary(), "flipped 1 face to orient the mesh consistently");
  EXPECT_EQ(m.F.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_TRUE(mesh_stats(m).oriented);
}

TEST(Repair, MoebiusStripIsReportedNotOrientable) {
  Mesh m = test::moebius_strip();
  const Mesh before = m;
  const RepairReport r = repair_mesh(m);
  EXPECT_FALSE(r.orientable);
  EXPECT_EQ(r.flipped_faces, 0);
  EXPECT_EQ(r.non_orientable_components, 1);
  EXPECT_EQ(r.first_non_orientable_component, 0);
  EXPECT_EQ(r.first_non_orientable_faces, 7);
  EXPECT_EQ(r.first_non_orientable_face, 0);
  EXPECT_FALSE(r.changed());
  EXPECT_EQ(m.F, before.F);
}

/// Every output vertex sits where its input vertex was (cut copies included).
void expect_same_positions(const Mesh& before, const Mesh& after, const RepairReport& r) {
  ASSERT_EQ(static_cast<Index>(r.face_origin.size()), after.num_faces());
  for (Index f = 0; f < after.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      // The corners of a face are the input face's corners, possibly flipped.
      const Index g = r.face_origin[f];
      bool found = false;
      for (int d = 0; d < 3; ++d)
        found |= after.V.row(after.F(f, c)) == before.V.row(before.F(g, d));
      EXPECT_TRUE(found) << "face " << f << " corner " << c;
    }
}

TEST(Repair, MoebiusStripIsCutOpenIntoADisk) {
  Mesh m = test::moebius_strip();
  const Mesh before = m;
  RepairOptions cut;
  cut.non_orientable = NonOrientable::Cut;
  const RepairReport r = repair_mesh(m, cut);
  EXPECT_TRUE(r.orientable);
  EXPECT_EQ(r.non_orientable_components, 1);
  EXPECT_EQ(r.cut_edges, 1);  // the walk meets itself once around the strip
  EXPECT_EQ(r.cut_vertices, 2);
  ASSERT_EQ(m.num_vertices(), 9);
  EXPECT_EQ(m.num_faces(), 7);
  const MeshStats s = mesh_stats(m);
  EXPECT_TRUE(s.manifold);
  EXPECT_TRUE(s.oriented);
  EXPECT_TRUE(s.orientable);
  EXPECT_EQ(s.boundary_loops, 1);  // a disk: the strip's boundary and both sides of the cut
  EXPECT_EQ(s.boundary_edges, 9);
  EXPECT_EQ(s.euler_characteristic, 1);
  EXPECT_EQ(r.summary(), "cut 1 non-orientable component open along 1 seam edge, flipped " +
                             std::to_string(r.flipped_faces) +
                             " faces to orient the mesh consistently");
  EXPECT_EQ(r.old_to_new, (std::vector<Index>{0, 1, 2, 3, 4, 5, 6}));
  expect_same_positions(before, m, r);
  valid_kernel(m);
}

TEST(Repair, KleinBottleIsCutOpenIntoAnOrientedManifold) {
  Mesh m = test::klein_bottle(8);
  ASSERT_FALSE(mesh_stats(m).orientable);
  const Mesh before = m;
  RepairOptions cut;
  cut.non_orientable = NonOrientable::Cut;
  const RepairReport r = repair_mesh(m, cut);
  EXPECT_TRUE(r.orientable);
  EXPECT_EQ(r.first_non_orientable_faces, 128);
  EXPECT_GT(r.cut_edges, 0);
  EXPECT_EQ(m.num_faces(), 128);
  EXPECT_EQ(m.num_vertices(), 64 + r.cut_vertices);
  const MeshStats s = mesh_stats(m);
  EXPECT_TRUE(s.manifold && s.oriented && s.orientable);
  EXPECT_GE(s.boundary_loops, 1);  // closed before: the seam is the only boundary
  EXPECT_EQ(s.boundary_edges, 2 * r.cut_edges);
  expect_same_positions(before, m, r);
  valid_kernel(m);
}

TEST(Repair, NonOrientableComponentIsDroppedAndTheClosedOneKept) {
  // A Moebius strip (faces 0-6) and a tetrahedron (faces 7-10) far from it.
  const Mesh strip = test::moebius_strip(), tet = test::tetrahedron();
  Mesh m;
  m.V.resize(strip.num_vertices() + tet.num_vertices(), 3);
  m.V << strip.V, (tet.V.array() + 5.0).matrix();
  m.F.resize(strip.num_faces() + tet.num_faces(), 3);
  m.F << (tet.F.array() + strip.num_vertices()).matrix(), strip.F;  // the tetrahedron first
  RepairOptions drop;
  drop.non_orientable = NonOrientable::Drop;
  Mesh refused = m;
  const RepairReport none = repair_mesh(refused);
  EXPECT_FALSE(none.orientable);
  EXPECT_EQ(none.first_non_orientable_component, 1);
  EXPECT_EQ(none.first_non_orientable_face, 4);

  const RepairReport r = repair_mesh(m, drop);
  EXPECT_TRUE(r.orientable);
  EXPECT_EQ(r.dropped_components, 1);
  EXPECT_EQ(r.dropped_faces, 7);
  EXPECT_EQ(r.unreferenced_vertices, 7);
  EXPECT_EQ(m.V, MatrixX3d((tet.V.array() + 5.0).matrix()));
  EXPECT_EQ(m.F, tet.F);
  EXPECT_EQ(r.face_origin, (std::vector<Index>{0, 1, 2, 3}));
  EXPECT_EQ(r.summary(),
            "dropped 1 non-orientable component (7 faces), removed 7 unreferenced vertices");
  const MeshStats s = mesh_stats(m);
  EXPECT_TRUE(s.manifold && s.oriented && s.orientable);
  EXPECT_EQ(s.boundary_loops, 0);
}

TEST(Repair, OrientableMeshIsTheSameWhateverTheNonOrientableChoice) {
  for (NonOrientable choice : {NonOrientable::Cut, NonOrientable::Drop}) {
    Mesh a = test::icosphere(2), b = a;
    b.F.row(3) << b.F(3, 0), b.F(3, 2), b.F(3, 1);  // one face flipped
    a = b;
    RepairOptions o;
    o.non_orientable = choice;
    o.split_non_manifold = true;
    const RepairReport ra = repair_mesh(a, o), rb = repair_mesh(b);
    EXPECT_EQ(a.F, b.F);
    EXPECT_EQ(a.V, b.V);
    EXPECT_EQ(ra.summary(), rb.summary());
  }
}

TEST(Repair, KeptFaceRepeatingAVertexIsNotANonOrientableComponent) {
  // A Moebius strip and, apart, the face (7, 7, 8) kept by remove_degenerate_faces = false:
  // its sides 7 -> 8 and 8 -> 7 are one face's, not a seam (as orient_consistently() says).
  Mesh m = test::moebius_strip();
  m.V.conservativeResize(9, 3);
  m.V.bottomRows(2) << 5, 5, 5, 6, 5, 5;
  m.F.conservativeResize(8, 3);
  m.F.row(7) << 7, 7, 8;
  RepairOptions drop;
  drop.non_orientable = NonOrientable::Drop;
  drop.remove_degenerate_faces = false;
  const RepairReport r = repair_mesh(m, drop);
  EXPECT_EQ(r.non_orientable_components, 1);
  EXPECT_EQ(r.dropped_faces, 7);
  EXPECT_EQ(m.F, (MatrixX3i(1, 3) << 0, 0, 1).finished());
}

TEST(Repair, PrepareNamesTheNonOrientableComponent) {
  const Mesh strip = test::moebius_strip(), tet = test::tetrahedron();
  Mesh m;
  m.V.resize(strip.num_vertices() + tet.num_vertices(), 3);
  m.V << strip.V, (tet.V.array() + 5.0).matrix();
  m.F.resize(strip.num_faces() + tet.num_faces(), 3);
  m.F << (tet.F.array() + strip.num_vertices()).matrix(), strip.F;
  PrepareOptions o;
  o.name = "two.off";
  o.face_to_source = {0, 1, 2, 3, 10, 11, 12, 13, 14, 15, 16};
  o.face_source = "the file";
  Mesh copy = m;
  try {
    prepare_mesh(copy, o);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "two.off: component 1 (7 faces, face 10 of the file among them) is not orientable "
              "(a Moebius strip or similar); NonOrientable::Cut cuts it open along a seam, "
              "NonOrientable::Drop removes it");
  }
  o.repair.non_orientable = NonOrientable::Drop;
  copy = m;
  const Preparation p = prepare_mesh(copy, o);
  EXPECT_EQ(p.changes,
            "dropped 1 non-orientable component (7 faces), removed 7 unreferenced vertices");
  EXPECT_EQ(copy.num_faces(), 4);

  Mesh only_strip = strip;
  try {
    prepare_mesh(only_strip, o);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "two.off: no component is orientable (1 component, 7 faces, all dropped); "
              "NonOrientable::Cut cuts them open instead");
  }
}

/// The refusal counts the other non-orientable components in the right number.
TEST(Repair, PrepareCountsTheOtherNonOrientableComponents) {
  const Mesh strip = test::moebius_strip();
  for (const int strips : {2, 3}) {
    Mesh m;
    m.V.resize(strips * strip.num_vertices(), 3);
    m.F.resize(strips * strip.num_faces(), 3);
    for (int s = 0; s < strips; ++s) {
      m.V.middleRows(s * strip.num_vertices(), strip.num_vertices()) =
          (strip.V.array() + 5.0 * s).matrix();
      m.F.middleRows(s * strip.num_faces(), strip.num_faces()) =
          (strip.F.array() + s * strip.num_vertices()).matrix();
    }
    try {
      prepare_mesh(m, PrepareOptions{});
      ADD_FAILURE() << "no exception";
    } catch (const InputError& e) {
      const std::string others = strips == 2 ? "; 1 other component is not orientable either)"
                                             : "; 2 other components are not orientable either)";
      EXPECT_NE(std::string(e.what()).find(others), std::string::npos) << e.what();
    }
  }
}

/// Two tetrahedra, the second translated so that its vertex 0 lands exactly on the
/// first one's vertex 0 position: the point contact must not be merged.
TEST(Repair, CoincidentVerticesAreKeptApartWhenMergingIsNonManifold) {
  const Mesh t = test::tetrahedron();
  Mesh m;
  m.V.resize(8, 3);
  m.F.resize(8, 3);
  m.V.topRows(4) = t.V;
  for (int i = 0; i < 4; ++i) m.V.row(4 + i) = 2.0 * t.V.row(0) - t.V.row(i);  // point reflection
  m.F.topRows(4) = t.F;
  m.F.bottomRows(4) = t.F.array() + 4;
  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.merged_vertices, 0);
  EXPECT_EQ(r.unmerged_coincident, 1);
  EXPECT_FALSE(r.changed());
  EXPECT_EQ(m.num_vertices(), 8);
  EXPECT_TRUE(mesh_stats(m).manifold);
  EXPECT_NE(r.summary().find("kept 1 coincident vertex apart"), std::string::npos);
}

Mesh bowtie() {  // two triangles sharing only vertex 0
  return make({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}});
}

TEST(Repair, NonManifoldVertexIsSplitByDefault) {
  Mesh m = bowtie();
  RepairOptions keep;
  keep.split_non_manifold_vertices = false;
  RepairReport r = repair_mesh(m, keep);
  EXPECT_FALSE(r.changed());
  EXPECT_EQ(mesh_stats(m).first_non_manifold_vertex, 0);

  r = repair_mesh(m);
  EXPECT_EQ(r.split_fan_vertices, 1);
  EXPECT_EQ(r.split_vertices, 0);
  EXPECT_EQ(r.detached_faces, 0);
  EXPECT_EQ(r.summary(), "split 1 non-manifold vertex");
  ASSERT_EQ(m.num_vertices(), 6);
  EXPECT_EQ(m.V.row(5), m.V.row(0));
  EXPECT_EQ(m.F.row(1), Eigen::RowVector3i(5, 3, 4));
  EXPECT_EQ(r.old_to_new[0], 0);
  const MeshStats s = mesh_stats(m);
  EXPECT_TRUE(s.manifold);
  EXPECT_EQ(s.components, 2);
  valid_kernel(m);
}

TEST(Repair, VertexOnANonManifoldEdgeIsLeftToSplitNonManifold) {
  // Three triangles on edge (0, 1) and a fourth touching vertex 0 only: without
  // split_non_manifold nothing is split (the refusal names the edge by its indices).
  Mesh m = make({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {-1, 0, 0}, {-1, 0, 1}},
                {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {0, 5, 6}});
  const RepairReport r = repair_mesh(m);
  EXPECT_FALSE(r.changed());
  EXPECT_FALSE(r.orientable);
  EXPECT_EQ(mesh_stats(m).non_manifold_edges, 1);
}

TEST(Repair, EdgeWithThreeFacesIsSplitIntoAManifold) {
  // Three triangles on edge (0, 1); face 2 is the one detached (face 1 pairs with 0).
  Mesh m = make({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}},
                {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  RepairOptions split;
  split.split_non_manifold = true;
  const RepairReport r = repair_mesh(m, split);
  EXPECT_EQ(r.detached_faces, 1);
  EXPECT_EQ(r.split_vertices, 2);
  ASSERT_EQ(m.num_vertices(), 7);
  EXPECT_EQ(m.F.row(2), Eigen::RowVector3i(5, 6, 4));
  EXPECT_EQ(m.V.row(5), m.V.row(0));
  EXPECT_EQ(m.V.row(6), m.V.row(1));
  const MeshStats s = mesh_stats(m);
  EXPECT_TRUE(s.manifold);
  EXPECT_TRUE(s.oriented);
  EXPECT_EQ(s.components, 2);
  EXPECT_EQ(r.summary(),
            "detached 1 face from non-manifold edges, added 2 vertex copies to split "
            "non-manifold vertices");
  valid_kernel(m);
}

TEST(Repair, ZeroAreaFacesAreCountedAndKept) {
  // Vertex 3 lies on edge (0, 1): the face (0, 3, 1) has three distinct corners, no area.
  Mesh m = make({{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 0, 0}}, {{0, 1, 2}, {0, 3, 1}});
  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.zero_area_faces, 1);
  EXPECT_EQ(r.first_zero_area_face, 1);
  EXPECT_EQ(m.num_faces(), 2);
}

TEST(Repair, BadIndicesAndCoordinatesThrowAndChangeNothing) {
  Mesh m = test::tetrahedron();
  m.F(2, 1) = 4;
  const Mesh before = m;
  EXPECT_THROW(repair_mesh(m), InputError);
  EXPECT_EQ(m.F, before.F);
  m = test::tetrahedron();
  m.F(0, 0) = -1;
  EXPECT_THROW(repair_mesh(m), InputError);
  m = test::tetrahedron();
  m.V(3, 2) = std::numeric_limits<double>::quiet_NaN();
  try {
    repair_mesh(m);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 3"), std::string::npos) << e.what();
  }
}

TEST(Repair, SplitQuadSoupBecomesTheGrid) {
  // A 3x2 grid given as a triangle soup (every face with its own corners): merging
  // gives back the grid exactly.
  const Mesh g = test::grid(3, 2);
  Mesh soup;
  soup.V.resize(3 * g.num_faces(), 3);
  soup.F.resize(g.num_faces(), 3);
  for (Index f = 0; f < g.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      soup.V.row(3 * f + c) = g.V.row(g.F(f, c));
      soup.F(f, c) = 3 * f + c;
    }
  const RepairReport r = repair_mesh(soup);
  EXPECT_EQ(soup.num_vertices(), g.num_vertices());
  EXPECT_EQ(r.merged_vertices, 3 * g.num_faces() - g.num_vertices());
  const MeshStats s = mesh_stats(soup), sg = mesh_stats(g);
  EXPECT_EQ(s.edges, sg.edges);
  EXPECT_EQ(s.boundary_loops, 1);
  EXPECT_TRUE(s.manifold && s.oriented);
  valid_kernel(soup);
}

}  // namespace
}  // namespace specsimp
