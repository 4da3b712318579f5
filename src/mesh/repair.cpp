/// @file repair.cpp
/// repair_mesh(): the repairs of RepairOptions, each one a pass over a working copy.

#include <specsimp/errors.h>
#include <specsimp/mesh.h>

#include "topology.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

namespace specsimp {
namespace {

using detail::edge_key;
using Face = std::array<Index, 3>;

bool repeats_vertex(const Face& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

/// The working state: positions (copies of split vertices are appended) and faces.
struct Work {
  std::vector<Eigen::Vector3d> V;
  std::vector<Face> F;

  Mesh to_mesh() const {
    Mesh m;
    m.V.resize(static_cast<Index>(V.size()), 3);
    for (size_t v = 0; v < V.size(); ++v) m.V.row(static_cast<Index>(v)) = V[v].transpose();
    m.F.resize(static_cast<Index>(F.size()), 3);
    for (size_t f = 0; f < F.size(); ++f)
      for (int c = 0; c < 3; ++c) m.F(static_cast<Index>(f), c) = F[f][c];
    return m;
  }
};

/// Removes the faces for which `drop(face)` holds; returns how many.
template <class Drop>
Index remove_faces(std::vector<Face>& faces, Drop drop) {
  const size_t before = faces.size();
  faces.erase(std::remove_if(faces.begin(), faces.end(), drop), faces.end());
  return static_cast<Index>(before - faces.size());
}

/// Removes faces whose vertex set repeats an earlier face's; returns how many.
Index remove_duplicates(std::vector<Face>& faces) {
  // Sorted corners with the face index: equal vertex sets are adjacent after sorting,
  // the first of a run being the earliest face.
  std::vector<std::pair<Face, Index>> sorted(faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    Face s = faces[f];
    std::sort(s.begin(), s.end());
    sorted[f] = {s, static_cast<Index>(f)};
  }
  std::sort(sorted.begin(), sorted.end());
  std::vector<char> repeat(faces.size(), 0);
  for (size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i].first == sorted[i - 1].first) repeat[sorted[i].second] = 1;
  std::vector<Face> kept;
  kept.reserve(faces.size());
  for (size_t f = 0; f < faces.size(); ++f)
    if (!repeat[f]) kept.push_back(faces[f]);
  const Index removed = static_cast<Index>(faces.size() - kept.size());
  faces = std::move(kept);
  return removed;
}

/// Vertices on a non-manifold element: non-manifold vertices and the ends of edges
/// with more than two faces.
std::vector<char> non_manifold_vertices(const Mesh& mesh) {
  std::vector<char> bad(static_cast<size_t>(mesh.num_vertices()), 0);
  std::unordered_map<uint64_t, int> count;
  for (Index f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (++count[edge_key(mesh.F(f, c), mesh.F(f, (c + 1) % 3))] > 2)
        bad[mesh.F(f, c)] = bad[mesh.F(f, (c + 1) % 3)] = 1;
  const auto vf = detail::vertex_faces(mesh);
  std::vector<Index> fan;
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    if (vf.size(v) > 1 && detail::vertex_fans(mesh, v, vf.begin(v), vf.size(v), fan) > 1) bad[v] = 1;
  return bad;
}

/// Merges exactly coincident vertices into the lowest index of their group, except the
/// groups whose merge makes a vertex or edge non-manifold. `rep` (vertex -> vertex) is
/// updated; faces that become degenerate are removed (counted as degenerate faces).
void merge_coincident(Work& w, std::vector<Index>& rep, RepairReport& report) {
  const Index n = static_cast<Index>(w.V.size());
  std::vector<Index> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](Index a, Index b) {
    const Eigen::Vector3d &p = w.V[a], &q = w.V[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    if (p.z() != q.z()) return p.z() < q.z();
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<Index> target(static_cast<size_t>(n));
  std::iota(target.begin(), target.end(), 0);
  bool any = false;
  for (Index i = 1; i < n; ++i)
    if (w.V[order[i]] == w.V[order[i - 1]]) {
      target[order[i]] = target[order[i - 1]];
      any = true;
    }
  if (!any) return;

  std::vector<Face> merged;
  for (;;) {
    merged.clear();
    for (const Face& t : w.F) {
      const Face m = {target[t[0]], target[t[1]], target[t[2]]};
      if (!repeats_vertex(m)) merged.push_back(m);
    }
    // Judge manifoldness as it will be after duplicate removal.
    Work probe{w.V, merged};
    remove_duplicates(probe.F);
    const std::vector<char> bad = non_manifold_vertices(probe.to_mesh());
    // Undo the merges whose representative ends up on a non-manifold element.
    std::vector<char> undo(static_cast<size_t>(n), 0);
    bool undone = false;
    for (Index v = 0; v < n; ++v)
      if (target[v] != v && bad[target[v]]) undo[target[v]] = 1;
    for (Index v = 0; v < n; ++v)
      if (target[v] != v && undo[target[v]]) {
        target[v] = v;
        ++report.unmerged_coincident;
        undone = true;
      }
    if (!undone) break;
  }
  for (Index v = 0; v < n; ++v) report.merged_vertices += target[v] != v;
  report.degenerate_faces += static_cast<Index>(w.F.size() - merged.size());
  w.F = std::move(merged);
  for (Index& r : rep) r = target[r];
}

/// Appends a copy of vertex v; returns its index.
Index copy_vertex(Work& w, Index v, RepairReport& report) {
  w.V.push_back(w.V[v]);
  ++report.split_vertices;
  return static_cast<Index>(w.V.size()) - 1;
}

/// Gives every fan but the first of each vertex its own copy of the vertex. Faces do not
/// join across an edge (v, u) when `detached` holds (face, edge key).
void split_fans(Work& w, const std::unordered_set<uint64_t>& detached, RepairReport& report) {
  const Mesh m = w.to_mesh();
  const auto vf = detail::vertex_faces(m);
  std::vector<Index> fan;
  for (Index v = 0; v < m.num_vertices(); ++v) {
    if (vf.size(v) < 2) continue;
    auto crosses = [&](Index f, Index u) {
      return detached.count((static_cast<uint64_t>(f) << 32) ^ edge_key(v, u)) == 0;
    };
    const Index fans = detail::vertex_fans(m, v, vf.begin(v), vf.size(v), fan, crosses);
    if (fans < 2) continue;
    std::vector<Index> copy(static_cast<size_t>(fans), v);
    for (Index k = 1; k < fans; ++k) copy[k] = copy_vertex(w, v, report);
    for (Index i = 0; i < vf.size(v); ++i)
      for (Index& c : w.F[vf.begin(v)[i]])
        if (c == v) c = copy[fan[i]];
  }
}

/// Per edge with more than two faces: the faces beyond the kept pair (the first face
/// and the first later face traversing the edge the other way, else the second).
std::vector<std::pair<Index, uint64_t>> extra_faces(const std::vector<Face>& faces) {
  std::unordered_map<uint64_t, std::vector<Index>> of;
  for (Index f = 0; f < static_cast<Index>(faces.size()); ++f)
    for (int c = 0; c < 3; ++c) of[edge_key(faces[f][c], faces[f][(c + 1) % 3])].push_back(f);
  auto forward = [&](Index f, uint64_t key) {  // traverses the edge as (min -> max)?
    const Index a = static_cast<Index>(key >> 32);
    for (int c = 0; c < 3; ++c)
      if (faces[f][c] == a) return faces[f][(c + 1) % 3] == static_cast<Index>(key & 0xffffffffu);
    return false;
  };
  std::vector<std::pair<Index, uint64_t>> extra;
  for (auto& [key, list] : of) {
    if (list.size() <= 2) continue;
    size_t partner = 1;
    for (size_t i = 1; i < list.size(); ++i)
      if (forward(list[i], key) != forward(list[0], key)) {
        partner = i;
        break;
      }
    for (size_t i = 1; i < list.size(); ++i)
      if (i != partner) extra.emplace_back(list[i], key);
  }
  std::sort(extra.begin(), extra.end());  // deterministic whatever the hash order
  return extra;
}

/// split_non_manifold: detach the extra faces of over-full edges, split vertex fans;
/// an edge still over-full after that (its faces stay joined around an end) has its
/// extra faces cut off with copies of both ends, and the fans are split again.
void split_non_manifold(Work& w, RepairReport& report) {
  std::unordered_set<uint64_t> detached;
  std::vector<std::pair<Index, uint64_t>> extra = extra_faces(w.F);
  std::unordered_set<Index> counted;
  for (const auto& [f, key] : extra) {
    detached.insert((static_cast<uint64_t>(f) << 32) ^ key);
    if (counted.insert(f).second) ++report.detached_faces;
  }
  split_fans(w, detached, report);
  extra = extra_faces(w.F);
  if (extra.empty()) return;
  for (const auto& [f, key] : extra) {
    const Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xffffffffu);
    for (Index& c : w.F[f])
      if (c == a || c == b) c = copy_vertex(w, c, report);
    if (counted.insert(f).second) ++report.detached_faces;
  }
  split_fans(w, {}, report);
}

}  // namespace

bool RepairReport::changed() const {
  return degenerate_faces + merged_vertices + duplicate_faces + detached_faces + split_vertices +
             flipped_faces + unreferenced_vertices > 0;
}

std::string RepairReport::summary() const {
  std::string s;
  auto add_phrase = [&s](Index n, const std::string& before, const std::string& after) {
    if (n == 0) return;
    if (!s.empty()) s += ", ";
    s += before + std::to_string(n) + after;
  };
  add_phrase(degenerate_faces, "removed ", " faces that repeat a vertex");
  add_phrase(merged_vertices, "merged ", " coincident vertices");
  add_phrase(unmerged_coincident, "kept ", " coincident vertices apart (merging them is non-manifold)");
  add_phrase(duplicate_faces, "removed ", " duplicate faces");
  add_phrase(detached_faces, "detached ", " faces from non-manifold edges");
  add_phrase(split_vertices, "added ", " vertex copies to split non-manifold vertices");
  add_phrase(flipped_faces, "flipped ", " faces to orient the mesh consistently");
  add_phrase(unreferenced_vertices, "removed ", " unreferenced vertices");
  return s;
}

RepairReport repair_mesh(Mesh& mesh, const RepairOptions& options) {
  const Index n0 = mesh.num_vertices();
  for (Index v = 0; v < n0; ++v)
    if (!mesh.V.row(v).allFinite())
      throw InputError("vertex " + std::to_string(v) + " has a non-finite coordinate");
  for (Index f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (mesh.F(f, c) < 0 || mesh.F(f, c) >= n0)
        throw InputError("face " + std::to_string(f) + " has vertex index " +
                         std::to_string(mesh.F(f, c)) + " out of range [0, " +
                         std::to_string(n0) + ")");

  RepairReport report;
  Work w;
  w.V.resize(static_cast<size_t>(n0));
  for (Index v = 0; v < n0; ++v) w.V[v] = mesh.V.row(v).transpose();
  w.F.resize(static_cast<size_t>(mesh.num_faces()));
  for (Index f = 0; f < mesh.num_faces(); ++f) w.F[f] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
  std::vector<Index> rep(static_cast<size_t>(n0));  // input vertex -> working vertex
  std::iota(rep.begin(), rep.end(), 0);

  if (options.remove_degenerate_faces) report.degenerate_faces += remove_faces(w.F, repeats_vertex);
  if (options.merge_coincident_vertices) merge_coincident(w, rep, report);
  if (options.remove_duplicate_faces) report.duplicate_faces = remove_duplicates(w.F);
  if (options.split_non_manifold) split_non_manifold(w, report);

  Mesh out = w.to_mesh();
  if (options.orient) {
    const Index flipped = orient_consistently(out);
    report.orientable = flipped >= 0;
    report.flipped_faces = std::max<Index>(flipped, 0);
  }

  if (options.remove_unreferenced_vertices) {
    std::vector<Index> new_index(static_cast<size_t>(out.num_vertices()), -1);
    for (Index f = 0; f < out.num_faces(); ++f)
      for (int c = 0; c < 3; ++c) new_index[out.F(f, c)] = 0;
    Index kept = 0;
    for (Index& i : new_index)
      if (i == 0) i = kept++;
    report.unreferenced_vertices = out.num_vertices() - kept;
    if (report.unreferenced_vertices > 0) {
      Mesh compact;
      compact.V.resize(kept, 3);
      for (Index v = 0; v < out.num_vertices(); ++v)
        if (new_index[v] >= 0) compact.V.row(new_index[v]) = out.V.row(v);
      compact.F.resize(out.num_faces(), 3);
      for (Index f = 0; f < out.num_faces(); ++f)
        for (int c = 0; c < 3; ++c) compact.F(f, c) = new_index[out.F(f, c)];
      out = std::move(compact);
    }
    for (Index& r : rep) r = new_index[r];
  }

  for (Index f = 0; f < out.num_faces(); ++f)
    if (!repeats_vertex({out.F(f, 0), out.F(f, 1), out.F(f, 2)}) && face_area(out, f) == 0.0) {
      if (report.zero_area_faces == 0) report.first_zero_area_face = f;
      ++report.zero_area_faces;
    }
  report.old_to_new = std::move(rep);
  mesh = std::move(out);
  return report;
}

}  // namespace specsimp
