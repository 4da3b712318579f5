// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file topology.h
/// Private helpers shared by mesh.cpp, repair.cpp and edit_mesh.cpp: union-find, undirected edge
/// keys, per-vertex face lists, the fans of faces around a vertex and the orientation walk.

#include <specsimp/errors.h>
#include <specsimp/mesh.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace specsimp::detail {

/// Union-find with path halving.
struct DisjointSets {
  std::vector<Index> parent;
  explicit DisjointSets(Index n) : parent(static_cast<size_t>(n)) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  Index find(Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(Index a, Index b) { parent[find(a)] = find(b); }
};

/// Key of the undirected edge {a, b}.
inline uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
}

/// Throws InputError naming the first face with a vertex index outside [0, #vertices).
inline void check_face_indices(const Mesh& mesh) {
  const Index nf = mesh.num_faces(), n = mesh.num_vertices();
  for (Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c)
      if (mesh.F(f, c) < 0 || mesh.F(f, c) >= n)
        throw InputError("face " + std::to_string(f) + " has vertex index " +
                         std::to_string(mesh.F(f, c)) + " out of range [0, " + std::to_string(n) +
                         ")");
}

/// Faces incident to each vertex, in increasing face order, as one array with offsets
/// (a counting sort of the corners: no per-vertex allocation).
struct VertexFaces {
  std::vector<Index> offset;  ///< faces of v: faces[offset[v] .. offset[v + 1])
  std::vector<Index> faces;
  Index size(Index v) const { return offset[v + 1] - offset[v]; }
  const Index* begin(Index v) const { return faces.data() + offset[v]; }
  const Index* end(Index v) const { return faces.data() + offset[v + 1]; }
};

inline VertexFaces vertex_faces(const Mesh& mesh) {
  check_face_indices(mesh);
  VertexFaces vf;
  const Index nv = mesh.num_vertices(), nf = mesh.num_faces();
  vf.offset.assign(static_cast<size_t>(nv) + 1, 0);
  for (Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) ++vf.offset[mesh.F(f, c) + 1];
  for (Index v = 0; v < nv; ++v) vf.offset[v + 1] += vf.offset[v];
  vf.faces.resize(static_cast<size_t>(vf.offset[nv]));
  std::vector<Index> fill(vf.offset.begin(), vf.offset.end() - 1);
  for (Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) vf.faces[fill[mesh.F(f, c)]++] = f;
  return vf;
}

/// Splits `faces` (the n faces around v) into fans: two faces are in one fan when they
/// are joined through edges (v, w) they share. corner(f, c) is vertex c of face f;
/// `crosses(f, w)` may forbid face f from joining across the edge (v, w). On return
/// fan[i] is the fan of faces[i], numbered 0, 1, ... in order of first appearance;
/// returns the number of fans. (Mesh and EditMesh faces alike: see the overloads.)
template <class Corner, class Crosses>
Index vertex_fans_of(Corner corner, Index v, const Index* faces, Index n, std::vector<Index>& fan,
                     Crosses crosses) {
  DisjointSets sets(n);
  // (w, local face index) per edge (v, w) a face may join across; faces sharing w are
  // adjacent after sorting.
  std::vector<std::pair<Index, Index>> spokes;
  spokes.reserve(static_cast<size_t>(2 * n));
  for (Index i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const Index w = corner(faces[i], c);
      if (w != v && crosses(faces[i], w)) spokes.emplace_back(w, i);
    }
  std::sort(spokes.begin(), spokes.end());
  for (size_t j = 1; j < spokes.size(); ++j)
    if (spokes[j].first == spokes[j - 1].first) sets.unite(spokes[j - 1].second, spokes[j].second);
  fan.assign(static_cast<size_t>(n), -1);
  std::vector<Index> root_fan(static_cast<size_t>(n), -1);
  Index fans = 0;
  for (Index i = 0; i < n; ++i) {
    const Index r = sets.find(i);
    if (root_fan[r] < 0) root_fan[r] = fans++;
    fan[i] = root_fan[r];
  }
  return fans;
}

/// vertex_fans_of() on a Mesh's faces.
template <class Crosses>
Index vertex_fans(const Mesh& mesh, Index v, const Index* faces, Index n, std::vector<Index>& fan,
                  Crosses crosses) {
  return vertex_fans_of([&mesh](Index f, int c) { return mesh.F(f, c); }, v, faces, n, fan,
                        crosses);
}

/// vertex_fans() with every shared edge joining.
inline Index vertex_fans(const Mesh& mesh, Index v, const Index* faces, Index n,
                         std::vector<Index>& fan) {
  return vertex_fans(mesh, v, faces, n, fan, [](Index, Index) { return true; });
}

/// The orientation walk of orient_faces(): what orient_consistently() applies and
/// repair_mesh() cuts along.
struct FaceOrientation {
  bool manifold = true;            ///< no edge has more than two faces (else the rest is empty)
  std::vector<char> flip;          ///< per face: turned to agree with the face it is reached from
  std::vector<Index> component;    ///< per face: its component, numbered by first face
  std::vector<Index> first_face;   ///< per component: the face its walk starts from
  std::vector<Index> faces;        ///< per component: its number of faces
  /// Per component: the edges (edge_key(), sorted) whose two faces disagree after the walk;
  /// empty when the component is orientable.
  std::vector<std::vector<uint64_t>> seam;
  /// Manifold and without a seam.
  bool orientable() const {
    return manifold && std::all_of(seam.begin(), seam.end(), [](const auto& s) { return s.empty(); });
  }
  /// Flips the faces of `mesh` (the walked mesh) marked in `flip`; returns how many.
  Index apply(Mesh& mesh) const {
    Index flipped = 0;
    for (Index f = 0; f < mesh.num_faces(); ++f)
      if (flip[f]) {
        std::swap(mesh.F(f, 1), mesh.F(f, 2));
        ++flipped;
      }
    return flipped;
  }
};

/// Breadth-first walk per component (face adjacency through shared edges) from its first
/// face: each face reached is flipped to agree with the face it is reached from, so the first
/// face of each component keeps its orientation. Stops with `manifold` false when an edge has
/// more than two faces (the faces around one end containing the other, counted with repeats).
/// Throws InputError for a face index out of range.
FaceOrientation orient_faces(const Mesh& mesh);

}  // namespace specsimp::detail
