// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/errors.h>
#include <specsimp/partition.h>

#include <metis.h>

#include <algorithm>
#include <numeric>

namespace specsimp {
namespace {

/// METIS on a (sub)graph; returns labels in [0, parts).
std::vector<int> metis(const Graph& g, int parts, bool recursive) {
  const int n = g.num_vertices();
  std::vector<int> labels(static_cast<size_t>(n), 0);
  if (parts <= 1 || n == 0) return labels;
  if (parts >= n) {
    std::iota(labels.begin(), labels.end(), 0);
    return labels;
  }
  if (g.adjncy.empty()) {  // no edges: deal the vertices round robin
    for (int i = 0; i < n; ++i) labels[i] = i % parts;
    return labels;
  }
  idx_t nvtxs = n, ncon = 1, nparts = parts, objval = 0;
  std::vector<idx_t> xadj(g.xadj.begin(), g.xadj.end()), adjncy(g.adjncy.begin(), g.adjncy.end());
  std::vector<idx_t> part(static_cast<size_t>(n), 0);
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 7;
  options[METIS_OPTION_NUMBERING] = 0;
  const int status =
      recursive ? METIS_PartGraphRecursive(&nvtxs, &ncon, xadj.data(), adjncy.data(), nullptr,
                                           nullptr, nullptr, &nparts, nullptr, nullptr, options,
                                           &objval, part.data())
                : METIS_PartGraphKway(&nvtxs, &ncon, xadj.data(), adjncy.data(), nullptr,
                                      nullptr, nullptr, &nparts, nullptr, nullptr, options,
                                      &objval, part.data());
  if (status != METIS_OK) throw NumericalError("METIS partitioning failed");
  for (int i = 0; i < n; ++i) labels[i] = static_cast<int>(part[i]);
  return labels;
}

/// Induced subgraph on `members` (sorted), with local indices.
Graph induced_subgraph(const Graph& g, const std::vector<int>& members, std::vector<int>& local) {
  Graph sub;
  sub.xadj.push_back(0);
  for (size_t i = 0; i < members.size(); ++i) local[members[i]] = static_cast<int>(i);
  for (int v : members) {
    for (int e = g.xadj[v]; e < g.xadj[v + 1]; ++e) {
      const int w = g.adjncy[e];
      if (local[w] >= 0) sub.adjncy.push_back(local[w]);
    }
    sub.xadj.push_back(static_cast<int>(sub.adjncy.size()));
  }
  for (int v : members) local[v] = -1;
  return sub;
}

}  // namespace

std::vector<int> partition_graph(const Graph& graph, int parts) {
  return metis(graph, std::clamp(parts, 1, std::max(1, graph.num_vertices())), false);
}

PartitionHierarchy hierarchical_partition(const Graph& graph, int coarsest_parts, int levels) {
  if (levels < 1) throw ParameterError("hierarchical_partition: levels must be >= 1");
  const int n = graph.num_vertices();
  PartitionHierarchy h;
  h.labels.resize(static_cast<size_t>(levels));
  h.parts.resize(static_cast<size_t>(levels));
  // Coarsest level first.
  h.labels[levels - 1] = partition_graph(graph, coarsest_parts);
  h.parts[levels - 1] = std::clamp(coarsest_parts, 1, std::max(1, n));
  std::vector<int> local(static_cast<size_t>(n), -1);
  for (int level = levels - 2; level >= 0; --level) {
    const std::vector<int>& parent = h.labels[level + 1];
    const int parent_parts = h.parts[level + 1];
    std::vector<std::vector<int>> members(static_cast<size_t>(parent_parts));
    for (int v = 0; v < n; ++v) members[parent[v]].push_back(v);
    std::vector<int>& labels = h.labels[level];
    labels.assign(static_cast<size_t>(n), 0);
    for (int p = 0; p < parent_parts; ++p) {
      const Graph sub = induced_subgraph(graph, members[p], local);
      const std::vector<int> halves = metis(sub, 2, true);
      for (size_t i = 0; i < members[p].size(); ++i) labels[members[p][i]] = 2 * p + halves[i];
    }
    h.parts[level] = 2 * parent_parts;
  }
  return h;
}

std::vector<std::vector<int>> part_adjacency(const Graph& graph, const std::vector<int>& labels,
                                             int parts) {
  std::vector<std::vector<int>> adj(static_cast<size_t>(parts));
  for (int v = 0; v < graph.num_vertices(); ++v)
    for (int e = graph.xadj[v]; e < graph.xadj[v + 1]; ++e) {
      const int a = labels[v], b = labels[graph.adjncy[e]];
      if (a != b) adj[a].push_back(b);
    }
  for (auto& list : adj) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return adj;
}

std::vector<std::vector<int>> color_batches(const std::vector<std::vector<int>>& adjacency) {
  const int n = static_cast<int>(adjacency.size());
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  // Largest degree first; ties by index for determinism.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return adjacency[a].size() > adjacency[b].size();
  });
  std::vector<int> color(static_cast<size_t>(n), -1);
  int num_colors = 0;
  std::vector<char> used;
  for (int p : order) {
    used.assign(static_cast<size_t>(num_colors) + 1, 0);
    for (int q : adjacency[p])
      if (color[q] >= 0) used[color[q]] = 1;
    int c = 0;
    while (used[c]) ++c;
    color[p] = c;
    num_colors = std::max(num_colors, c + 1);
  }
  std::vector<std::vector<int>> batches(static_cast<size_t>(num_colors));
  for (int p = 0; p < n; ++p) batches[color[p]].push_back(p);
  return batches;
}

}  // namespace specsimp
