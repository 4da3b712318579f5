// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file partition.h
/// Graph partitioning (METIS) and batch scheduling by greedy colouring (§3.1.1-3.1.4).
/// Knows graphs, not meshes. The only module that includes METIS.

#include <vector>

namespace specsimp {

/// Undirected graph in compressed sparse row form (each edge stored both ways).
struct Graph {
  std::vector<int> xadj;    ///< n+1 offsets
  std::vector<int> adjncy;  ///< neighbours
  int num_vertices() const { return xadj.empty() ? 0 : static_cast<int>(xadj.size()) - 1; }
};

/// Balanced k-way partition with a minimal edge cut (METIS_PartGraphKway, fixed seed,
/// so the result is deterministic). parts is clamped to [1, n].
/// @return n labels in [0, parts)
std::vector<int> partition_graph(const Graph& graph, int parts);

/// Hierarchical partitioning (§3.1.2): the graph is split into `coarsest_parts`
/// parts, then every part is bisected, `levels - 1` times.
/// labels[0] is the finest level (coarsest_parts * 2^(levels-1) parts) and
/// labels[levels-1] the coarsest; a finest part p lies inside coarser part p >> j.
struct PartitionHierarchy {
  std::vector<std::vector<int>> labels;  ///< per level, per vertex
  std::vector<int> parts;                ///< number of parts per level
};
PartitionHierarchy hierarchical_partition(const Graph& graph, int coarsest_parts, int levels);

/// Adjacency between parts: parts a != b are neighbours if a graph edge joins them.
/// @return per part, its sorted neighbour parts
std::vector<std::vector<int>> part_adjacency(const Graph& graph, const std::vector<int>& labels,
                                             int parts);

/// Greedy colouring, largest degree first (Welsh-Powell, §3.1.4): no two neighbours
/// share a colour and at most max_degree + 1 colours are used.
/// @return the batches: parts grouped by colour, each batch sorted
std::vector<std::vector<int>> color_batches(const std::vector<std::vector<int>>& adjacency);

}  // namespace specsimp
