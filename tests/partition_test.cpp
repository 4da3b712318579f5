// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/edit_mesh.h>
#include <specsimp/io.h>
#include <specsimp/partition.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "test_meshes.h"

using namespace specsimp;

namespace {

Graph mesh_graph(const Mesh& mesh) {
  EditMesh m(mesh);
  Graph g;
  g.xadj.push_back(0);
  for (Index v = 0; v < m.vertex_capacity(); ++v) {
    auto nb = m.neighbors(v);
    std::sort(nb.begin(), nb.end());
    g.adjncy.insert(g.adjncy.end(), nb.begin(), nb.end());
    g.xadj.push_back(static_cast<int>(g.adjncy.size()));
  }
  return g;
}

}  // namespace

TEST(Partition, BalancedAndDeterministic) {
  const Graph g = mesh_graph(read_mesh(test::data_path("bunny.off")));
  const auto a = partition_graph(g, 15);
  const auto b = partition_graph(g, 15);
  EXPECT_EQ(a, b);
  std::vector<int> sizes(15, 0);
  for (int l : a) ++sizes[l];
  const int mn = *std::min_element(sizes.begin(), sizes.end());
  const int mx = *std::max_element(sizes.begin(), sizes.end());
  EXPECT_GT(mn, 0);
  EXPECT_LT(mx, 1.1 * 3485 / 15);
}

TEST(Partition, EachEdgeInAtMostOnePartition) {
  // Ownership (§3.1.1): an edge belongs to the partition holding both its ends, to none
  // when they differ (edge-cut region).
  const Graph g = mesh_graph(read_mesh(test::data_path("bunny.off")));
  const auto labels = partition_graph(g, 12);
  int owned = 0, cut = 0;
  for (int v = 0; v < g.num_vertices(); ++v)
    for (int e = g.xadj[v]; e < g.xadj[v + 1]; ++e) {
      const int w = g.adjncy[e];
      if (w < v) continue;
      std::set<int> owners;
      for (int p = 0; p < 12; ++p)
        if (labels[v] == p && labels[w] == p) owners.insert(p);
      EXPECT_LE(owners.size(), 1u);
      (owners.empty() ? cut : owned)++;
    }
  EXPECT_GT(owned, 0);
  EXPECT_GT(cut, 0);
  EXPECT_LT(cut, owned / 5);  // minimal edge cut: a small fraction
}

TEST(Partition, ColouringIsValid) {
  const Graph g = mesh_graph(read_mesh(test::data_path("bunny.off")));
  for (int parts : {2, 8, 17, 40}) {
    const auto labels = partition_graph(g, parts);
    const auto adj = part_adjacency(g, labels, parts);
    const auto batches = color_batches(adj);
    size_t max_degree = 0;
    for (const auto& a : adj) max_degree = std::max(max_degree, a.size());
    EXPECT_LE(batches.size(), max_degree + 1);
    std::vector<int> color(parts, -1);
    int total = 0;
    for (size_t c = 0; c < batches.size(); ++c)
      for (int p : batches[c]) {
        EXPECT_EQ(color[p], -1);
        color[p] = static_cast<int>(c);
        ++total;
      }
    EXPECT_EQ(total, parts);
    for (int p = 0; p < parts; ++p)
      for (int q : adj[p]) EXPECT_NE(color[p], color[q]) << p << " " << q;
  }
}

TEST(Partition, HierarchyNests) {
  const Graph g = mesh_graph(read_mesh(test::data_path("bunny.off")));
  const PartitionHierarchy h = hierarchical_partition(g, 3, 3);
  ASSERT_EQ(h.parts, (std::vector<int>{12, 6, 3}));
  for (int v = 0; v < g.num_vertices(); ++v) {
    EXPECT_EQ(h.labels[0][v] >> 1, h.labels[1][v]);
    EXPECT_EQ(h.labels[1][v] >> 1, h.labels[2][v]);
  }
}
