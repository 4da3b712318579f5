// SPDX-License-Identifier: GPL-3.0-or-later
/// @file repair.cpp
/// repair_mesh(): the repairs of RepairOptions, each one a pass over a working copy.

#include <specsimp/errors.h>
#include <specsimp/mesh.h>
#include <specsimp/repair.h>

#include "counted.h"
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

/// The working state: positions (copies of split vertices are appended), faces, the
/// input face each one comes from and the input vertex each vertex comes from.
struct Work {
  std::vector<Eigen::Vector3d> V;
  std::vector<Face> F;
  std::vector<Index> origin;
  std::vector<Index> source;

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

/// Removes the faces f for which `drop(f)` holds (in order, with their origin); returns
/// how many.
template <class Drop>
Index remove_faces(Work& w, Drop drop) {
  size_t kept = 0;
  for (size_t f = 0; f < w.F.size(); ++f)
    if (!drop(static_cast<Index>(f))) {
      w.F[kept] = w.F[f];
      if (!w.origin.empty()) w.origin[kept] = w.origin[f];
      ++kept;
    }
  const Index removed = static_cast<Index>(w.F.size() - kept);
  w.F.resize(kept);
  if (!w.origin.empty()) w.origin.resize(kept);
  return removed;
}

/// Per face: its vertex set repeats an earlier face's.
std::vector<char> duplicate_faces(const std::vector<Face>& faces) {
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
  return repeat;
}

/// Removes faces whose vertex set repeats an earlier face's; returns how many.
Index remove_duplicates(Work& w) {
  const std::vector<char> repeat = duplicate_faces(w.F);
  return remove_faces(w, [&](Index f) { return repeat[f] != 0; });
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
    if (vf.size(v) > 1 && detail::vertex_fans(mesh, v, vf.begin(v), vf.size(v), fan) > 1)
      bad[v] = 1;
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

  auto merge = [&](const Face& t) -> Face { return {target[t[0]], target[t[1]], target[t[2]]}; };
  for (;;) {
    // Judge manifoldness as it will be after duplicate removal.
    Work probe{w.V, {}, {}, {}};
    for (const Face& t : w.F)
      if (!repeats_vertex(merge(t))) probe.F.push_back(merge(t));
    remove_duplicates(probe);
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
  for (Face& t : w.F) t = merge(t);
  report.degenerate_faces += remove_faces(w, [&](Index f) { return repeats_vertex(w.F[f]); });
  for (Index& r : rep) r = target[r];
}

/// Appends a copy of vertex v and counts it in `copies`; returns its index.
Index copy_vertex(Work& w, Index v, Index& copies) {
  w.V.push_back(w.V[v]);
  w.source.push_back(w.source[v]);
  ++copies;
  return static_cast<Index>(w.V.size()) - 1;
}

/// Gives every fan but the first of each vertex v its own copy of v (counted in `copies`)
/// where `consider(m, vf, v)` holds (m: the faces as a Mesh, vf: its vertex_faces();
/// asked only of vertices with several fans). Faces f do not join across the edge (v, u)
/// where `crosses(v, f, u)` is false. Returns the number of vertices split.
template <class Consider, class Crosses>
Index split_fans(Work& w, Consider consider, Crosses crosses, Index& copies) {
  const Mesh m = w.to_mesh();
  const auto vf = detail::vertex_faces(m);
  std::vector<Index> fan;
  Index split = 0;
  for (Index v = 0; v < m.num_vertices(); ++v) {
    if (vf.size(v) < 2) continue;
    const Index fans = detail::vertex_fans(m, v, vf.begin(v), vf.size(v), fan,
                                           [&](Index f, Index u) { return crosses(v, f, u); });
    if (fans < 2 || !consider(m, vf, v)) continue;
    ++split;
    std::vector<Index> copy(static_cast<size_t>(fans), v);
    for (Index k = 1; k < fans; ++k) copy[k] = copy_vertex(w, v, copies);
    for (Index i = 0; i < vf.size(v); ++i)
      for (Index& c : w.F[vf.begin(v)[i]])
        if (c == v) c = copy[fan[i]];
  }
  return split;
}

/// Every vertex: consider it.
bool any_vertex(const Mesh&, const detail::VertexFaces&, Index) { return true; }

/// Joins every face across every edge.
bool always_crosses(Index, Index, Index) { return true; }

/// split_non_manifold_vertices: the vertices where several fans meet, none of whose
/// edges has more than two faces, get a copy per extra fan.
void split_non_manifold_vertices(Work& w, RepairReport& report) {
  // No edge (v, u) has more than two faces: u is a corner of at most two faces of v.
  std::vector<Index> others;
  auto manifold_edges = [&others](const Mesh& m, const detail::VertexFaces& vf, Index v) {
    others.clear();
    for (const Index* g = vf.begin(v); g != vf.end(v); ++g)
      for (int c = 0; c < 3; ++c)
        if (m.F(*g, c) != v) others.push_back(m.F(*g, c));
    std::sort(others.begin(), others.end());
    for (size_t i = 2; i < others.size(); ++i)
      if (others[i] == others[i - 2]) return false;
    return true;
  };
  Index copies = 0;
  report.split_fan_vertices = split_fans(w, manifold_edges, always_crosses, copies);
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
  split_fans(
      w, any_vertex,
      [&](Index v, Index f, Index u) {
        return detached.count((static_cast<uint64_t>(f) << 32) ^ edge_key(v, u)) == 0;
      },
      report.split_vertices);
  extra = extra_faces(w.F);
  if (extra.empty()) return;
  for (const auto& [f, key] : extra) {
    const Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xffffffffu);
    for (Index& c : w.F[f])
      if (c == a || c == b) c = copy_vertex(w, c, report.split_vertices);
    if (counted.insert(f).second) ++report.detached_faces;
  }
  split_fans(w, any_vertex, always_crosses, report.split_vertices);
}

/// The components that cannot be oriented (`o`: the walk of the faces, which found one),
/// refused, cut along the walk's seam or dropped as options.non_orientable says. Only when
/// every edge has at most two faces (otherwise the mesh is left as it is, not orientable).
void repair_non_orientable(Work& w, const detail::FaceOrientation& o,
                           const RepairOptions& options, RepairReport& report) {
  report.orientable = false;
  if (!o.manifold) return;  // a third face on an edge: orientation is not defined
  const Index nf = static_cast<Index>(w.F.size()), components = static_cast<Index>(o.seam.size());
  std::vector<char> bad(static_cast<size_t>(components), 0);
  for (Index id = 0; id < components; ++id) {
    bad[id] = !o.seam[id].empty();
    if (bad[id] && report.non_orientable_components++ == 0) {
      report.first_non_orientable_component = id;
      report.first_non_orientable_faces = o.faces[id];
      report.first_non_orientable_face = w.origin[o.first_face[id]];
    }
  }
  switch (options.non_orientable) {
    case NonOrientable::Refuse:
      return;
    case NonOrientable::Drop:
      for (char b : bad) report.dropped_components += b;
      report.dropped_faces = remove_faces(w, [&](Index f) { return bad[o.component[f]] != 0; });
      break;
    case NonOrientable::Cut: {
      for (Index f = 0; f < nf; ++f)
        if (bad[o.component[f]] && o.flip[f]) {
          std::swap(w.F[f][1], w.F[f][2]);
          ++report.flipped_faces;
        }
      std::vector<uint64_t> seam;
      for (const auto& edges : o.seam) seam.insert(seam.end(), edges.begin(), edges.end());
      std::sort(seam.begin(), seam.end());
      std::vector<char> on_seam(w.V.size(), 0);
      for (uint64_t key : seam) on_seam[key >> 32] = on_seam[key & 0xffffffffu] = 1;
      report.cut_edges = static_cast<Index>(seam.size());
      split_fans(
          w, [&](const Mesh&, const detail::VertexFaces&, Index v) { return on_seam[v] != 0; },
          [&](Index v, Index, Index u) {
            return !std::binary_search(seam.begin(), seam.end(), edge_key(v, u));
          },
          report.cut_vertices);
      break;
    }
  }
  report.orientable = true;
}

}  // namespace

bool RepairReport::changed() const {
  return degenerate_faces + merged_vertices + duplicate_faces + split_fan_vertices +
             detached_faces + split_vertices + cut_edges + dropped_faces + flipped_faces +
             unreferenced_vertices >
         0;
}

const char* non_orientable_name(NonOrientable choice) {
  switch (choice) {
    case NonOrientable::Cut:
      return "cut";
    case NonOrientable::Drop:
      return "drop";
    case NonOrientable::Refuse:
      break;
  }
  return "refuse";
}

NonOrientable non_orientable_from_name(const std::string& name) {
  for (NonOrientable c : {NonOrientable::Refuse, NonOrientable::Cut, NonOrientable::Drop})
    if (name == non_orientable_name(c)) return c;
  throw ParameterError("unknown choice for non-orientable components '" + name +
                       "' (available: refuse, cut, drop)");
}

std::string RepairReport::summary() const {
  using detail::counted;
  std::string s;
  auto add = [&s](Index n, const std::string& phrase) {
    if (n == 0) return;
    if (!s.empty()) s += ", ";
    s += phrase;
  };
  add(degenerate_faces, "removed " + counted(degenerate_faces, "face that repeats a vertex",
                                             "faces that repeat a vertex"));
  add(merged_vertices,
      "merged " + counted(merged_vertices, "coincident vertex", "coincident vertices"));
  add(unmerged_coincident,
      "kept " + counted(unmerged_coincident, "coincident vertex", "coincident vertices") +
          " apart (merging them is non-manifold)");
  add(duplicate_faces, "removed " + counted(duplicate_faces, "duplicate face", "duplicate faces"));
  add(split_fan_vertices, "split " + counted(split_fan_vertices, "non-manifold vertex",
                                             "non-manifold vertices"));
  add(detached_faces,
      "detached " + counted(detached_faces, "face", "faces") + " from non-manifold edges");
  add(split_vertices, "added " + counted(split_vertices, "vertex copy", "vertex copies") +
                          " to split non-manifold vertices");
  add(cut_edges > 0 ? non_orientable_components : 0,
      "cut " +
          counted(non_orientable_components, "non-orientable component",
                  "non-orientable components") +
          " open along " + counted(cut_edges, "seam edge", "seam edges"));
  add(dropped_components,
      "dropped " +
          counted(dropped_components, "non-orientable component", "non-orientable components") +
          " (" + counted(dropped_faces, "face", "faces") + ")");
  add(flipped_faces,
      "flipped " + counted(flipped_faces, "face", "faces") + " to orient the mesh consistently");
  add(unreferenced_vertices, "removed " + counted(unreferenced_vertices, "unreferenced vertex",
                                                  "unreferenced vertices"));
  return s;
}

RepairReport repair_mesh(Mesh& mesh, const RepairOptions& options) {
  const Index n0 = mesh.num_vertices();
  for (Index v = 0; v < n0; ++v)
    if (!mesh.V.row(v).allFinite())
      throw InputError("vertex " + std::to_string(v) + " has a non-finite coordinate");
  detail::check_face_indices(mesh);

  RepairReport report;
  Work w;
  w.V.resize(static_cast<size_t>(n0));
  for (Index v = 0; v < n0; ++v) w.V[v] = mesh.V.row(v).transpose();
  w.F.resize(static_cast<size_t>(mesh.num_faces()));
  for (Index f = 0; f < mesh.num_faces(); ++f) w.F[f] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
  w.origin.resize(w.F.size());
  std::iota(w.origin.begin(), w.origin.end(), 0);
  w.source.resize(w.V.size());
  std::iota(w.source.begin(), w.source.end(), 0);
  std::vector<Index> rep(static_cast<size_t>(n0));  // input vertex -> working vertex
  std::iota(rep.begin(), rep.end(), 0);

  if (options.remove_degenerate_faces)
    report.degenerate_faces += remove_faces(w, [&](Index f) { return repeats_vertex(w.F[f]); });
  if (options.merge_coincident_vertices) merge_coincident(w, rep, report);
  if (options.remove_duplicate_faces) report.duplicate_faces = remove_duplicates(w);
  if (options.split_non_manifold_vertices) split_non_manifold_vertices(w, report);
  if (options.split_non_manifold) split_non_manifold(w, report);

  Mesh out = w.to_mesh();
  if (options.orient || options.non_orientable != NonOrientable::Refuse) {
    // One walk tells whether every component is orientable and, with `orient`, what to flip.
    detail::FaceOrientation o = detail::orient_faces(out);
    if (!o.orientable()) {
      repair_non_orientable(w, o, options, report);
      if (report.orientable) {
        out = w.to_mesh();
        if (options.orient) o = detail::orient_faces(out);
        SPECSIMP_ASSERT(!options.orient || o.orientable(), "a cut or dropped mesh is orientable");
      }
    }
    if (options.orient && o.orientable()) report.flipped_faces += o.apply(out);
  }

  report.new_to_old = w.source;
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
      std::vector<Index> new_to_old(static_cast<size_t>(kept));
      for (Index v = 0; v < out.num_vertices(); ++v)
        if (new_index[v] >= 0) {
          compact.V.row(new_index[v]) = out.V.row(v);
          new_to_old[new_index[v]] = w.source[v];
        }
      report.new_to_old = std::move(new_to_old);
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
  report.face_origin = std::move(w.origin);
  mesh = std::move(out);
  return report;
}

}  // namespace specsimp
