// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/mesh.h>
#include <specsimp/repair.h>

#include <gtest/gtest.h>
#include <array>
#include <cmath>

#include <map>

#include "../src/mesh/topology.h"
#include "test_meshes.h"

using namespace specsimp;

TEST(Mesh, StatsOfClosedSphere) {
  const MeshStats s = mesh_stats(test::icosphere(2));
  EXPECT_EQ(s.vertices, 162);
  EXPECT_EQ(s.faces, 320);
  EXPECT_EQ(s.edges, 480);
  EXPECT_EQ(s.components, 1);
  EXPECT_EQ(s.boundary_loops, 0);
  EXPECT_EQ(s.euler_characteristic, 2);
  EXPECT_EQ(s.genus, 0);
  EXPECT_TRUE(s.manifold);
  EXPECT_TRUE(s.oriented);
}

TEST(Mesh, StatsOfGridWithBoundary) {
  const MeshStats s = mesh_stats(test::grid(3, 2));
  EXPECT_EQ(s.boundary_loops, 1);
  EXPECT_EQ(s.boundary_edges, 10);
  EXPECT_EQ(s.euler_characteristic, 1);
  EXPECT_EQ(s.genus, 0);
  EXPECT_NEAR(s.area, 6.0, 1e-12);
}

TEST(Mesh, StatsOfTorusAndComponents) {
  const MeshStats t = mesh_stats(read_mesh(test::data_path("tiny_torus.obj")));
  EXPECT_EQ(t.genus, 1);
  EXPECT_EQ(t.euler_characteristic, 0);
  const MeshStats m = mesh_stats(read_mesh(test::data_path("multiple_objects.off")));
  EXPECT_EQ(m.components, 5);
  EXPECT_EQ(m.euler_characteristic, 10);
  EXPECT_EQ(m.boundary_loops, 0);
}

TEST(Mesh, NonManifoldEdgeDetected) {
  // Three triangles on one edge.
  Mesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  m.F.resize(3, 3);
  m.F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  const MeshStats s = mesh_stats(m);
  EXPECT_EQ(s.non_manifold_edges, 1);
  EXPECT_EQ(s.first_non_manifold_edge[0], 0);
  EXPECT_EQ(s.first_non_manifold_edge[1], 1);
  EXPECT_FALSE(s.manifold);
}

TEST(Mesh, NonManifoldVertexDetected) {
  // Two triangles touching at a single vertex (bow tie).
  Mesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 3, 4;
  const MeshStats s = mesh_stats(m);
  EXPECT_EQ(s.non_manifold_vertices, 1);
  EXPECT_EQ(s.first_non_manifold_vertex, 0);
  EXPECT_FALSE(s.manifold);
}

TEST(Mesh, StatsOfCamelheadMatchCountsFromFaces) {
  // Edges, boundary edges and loops on a real open mesh against direct counts: each
  // undirected edge once, a boundary edge in one face, V - E + F = chi.
  const Mesh mesh = read_mesh(test::data_path("camelhead.off"));
  const MeshStats s = mesh_stats(mesh);
  std::map<std::pair<Index, Index>, int> uses;
  for (Index f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Index a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  Index boundary = 0;
  for (const auto& [e, n] : uses) boundary += n == 1;
  EXPECT_EQ(s.edges, static_cast<Index>(uses.size()));
  EXPECT_EQ(s.boundary_edges, boundary);
  EXPECT_GT(s.boundary_edges, 0);
  EXPECT_EQ(s.boundary_loops, count_boundary_loops(mesh));
  EXPECT_EQ(s.euler_characteristic, s.vertices - s.edges + s.faces);
  EXPECT_TRUE(s.manifold);
  EXPECT_TRUE(s.oriented);
}

TEST(Mesh, StatsRefuseFaceIndicesOutOfRange) {
  Mesh m = test::grid(2, 2);
  m.F(1, 2) = m.num_vertices();
  EXPECT_THROW(mesh_stats(m), InputError);
  m.F(1, 2) = -1;
  EXPECT_THROW(mesh_stats(m), InputError);
}

TEST(Mesh, NormalizeUnitArea) {
  Mesh m = test::grid(2, 2);
  const double scale = normalize_unit_area(m);
  EXPECT_NEAR(scale, 0.5, 1e-15);
  EXPECT_NEAR(surface_area(m), 1.0, 1e-14);
}

TEST(Mesh, OrientConsistently) {
  Mesh m = test::icosphere(1);
  const Mesh original = m;
  for (Index f = 0; f < m.num_faces(); f += 3) std::swap(m.F(f, 1), m.F(f, 2));
  ASSERT_FALSE(mesh_stats(m).oriented);
  const Index flipped = orient_consistently(m);
  EXPECT_GT(flipped, 0);
  EXPECT_TRUE(mesh_stats(m).oriented);
  // Same orientation as the original everywhere, or opposite everywhere.
  int same = 0;
  for (Index f = 0; f < m.num_faces(); ++f) same += m.F.row(f) == original.F.row(f);
  EXPECT_TRUE(same == m.num_faces() || same == 0) << same;
}

namespace {
/// A closed fan of n triangles around vertex 0 (a disk with one boundary loop).
Mesh fan(Index n) {
  Mesh m;
  m.V.resize(n + 1, 3);
  m.V.row(0) << 0, 0, 0;
  for (Index i = 0; i < n; ++i) {
    const double t = 2 * M_PI * double(i) / double(n);
    m.V.row(i + 1) << std::cos(t), std::sin(t), 0;
  }
  m.F.resize(n, 3);
  for (Index i = 0; i < n; ++i) m.F.row(i) << 0, i + 1, (i + 1) % n + 1;
  return m;
}
}  // namespace

TEST(Mesh, OrientConsistentlyAroundAHighValenceVertex) {
  // Faces are found through the end of an edge with fewer faces: a vertex of valence
  // 60000 costs no quadratic search.
  Mesh m = fan(60000);
  for (Index f = 1; f < m.num_faces(); f += 2) std::swap(m.F(f, 1), m.F(f, 2));
  EXPECT_EQ(orient_consistently(m), 30000);  // face 0 keeps its orientation
  const MeshStats s = mesh_stats(m);
  EXPECT_TRUE(s.oriented && s.manifold);
  EXPECT_EQ(s.boundary_loops, 1);
  for (Index f = 0; f < m.num_faces(); ++f) EXPECT_EQ(m.F(f, 1), f + 1);
  // A third face on the edge (0, 1) is non-manifold: nothing to orient.
  m.F.conservativeResize(m.num_faces() + 1, 3);
  m.F.row(m.num_faces() - 1) << 0, 1, 5;
  const MatrixX3i before = m.F;
  EXPECT_EQ(orient_consistently(m), -1);
  EXPECT_EQ(m.F, before);
}

TEST(Mesh, OrientConsistentlyRefusesFaceIndicesOutOfRange) {
  Mesh m = test::grid(1, 1);
  m.F(1, 2) = m.num_vertices();
  const MatrixX3i before = m.F;
  EXPECT_THROW(orient_consistently(m), InputError);
  EXPECT_EQ(m.F, before);
  m.F(1, 2) = -1;
  EXPECT_THROW(orient_consistently(m), InputError);
}

TEST(Mesh, MoebiusStripIsNotOrientable) {
  Mesh m = test::moebius_strip();
  const Mesh before = m;
  EXPECT_EQ(orient_consistently(m), -1);
  EXPECT_EQ(m.F, before.F);
}

// The fan count shared by mesh_stats(), repair_mesh() and EditMesh::validate(), on any
// face accessor: a bowtie (two triangles touching at vertex 0) has two fans there, a
// disk one.
TEST(Topology, VertexFansOfAnyFaceAccessor) {
  const std::vector<std::array<Index, 3>> bowtie = {{0, 1, 2}, {0, 3, 4}};
  const std::vector<std::array<Index, 3>> disk = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}};
  const std::vector<Index> two = {0, 1}, three = {0, 1, 2};
  std::vector<Index> fan;
  auto all = [](Index, Index) { return true; };
  auto corner = [](const std::vector<std::array<Index, 3>>& faces) {
    return [&faces](Index f, int c) { return faces[f][c]; };
  };
  EXPECT_EQ(detail::vertex_fans_of(corner(bowtie), 0, two.data(), 2, fan, all), 2);
  EXPECT_EQ(fan, (std::vector<Index>{0, 1}));
  EXPECT_EQ(detail::vertex_fans_of(corner(disk), 0, three.data(), 3, fan, all), 1);
  // An edge no face may cross splits the disk at it.
  EXPECT_EQ(detail::vertex_fans_of(corner(disk), 0, three.data(), 3, fan,
                                   [](Index, Index w) { return w != 2; }),
            1);
  EXPECT_EQ(detail::vertex_fans_of(corner(disk), 0, three.data(), 3, fan,
                                   [](Index, Index w) { return w == 1; }),
            2);
}
