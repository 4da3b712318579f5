// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/edit_mesh.h>
#include <specsimp/errors.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "topology.h"

namespace specsimp {
namespace {

using detail::edge_key;

inline bool contains(const std::array<Index, 3>& f, Index v) {
  return f[0] == v || f[1] == v || f[2] == v;
}

inline int corner_of(const std::array<Index, 3>& f, Index v) {
  return f[0] == v ? 0 : f[1] == v ? 1 : f[2] == v ? 2 : -1;
}

inline Eigen::Vector3d tri_normal(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c) {
  return (b - a).cross(c - a);
}

/// True if the (unnormalised) normal n of a triangle with the given edge vectors is
/// degenerate relative to the triangle's size.
inline bool degenerate(const Eigen::Vector3d& n, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c) {
  const double scale = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  return !(n.norm() > 1e-10 * scale);
}

/// Cosine of the angle between two normals, clamped to [-1, 1]: -1 (opposite) when
/// either is zero; 1 (no angle) when it is not a number (an overflowing product).
inline double spoke_cosine(const Eigen::Vector3d& n1, const Eigen::Vector3d& n2) {
  const double d = n1.norm() * n2.norm();
  if (!(d > 0)) return -1.0;
  const double c = std::clamp(n1.dot(n2) / d, -1.0, 1.0);
  return std::isnan(c) ? 1.0 : c;
}

/// Stars up to this many faces are searched pair by pair; larger ones (a vertex of high
/// valence) are sorted instead, so that a check costs O(d log d), not O(d^2).
constexpr size_t kFewFaces = 32;

/// The distinct entries of `all` in the order of their first appearance.
void distinct_in_order(std::vector<Index>& all) {
  thread_local std::vector<std::pair<Index, size_t>> order;
  order.clear();
  for (size_t i = 0; i < all.size(); ++i) order.emplace_back(all[i], i);
  std::sort(order.begin(), order.end());
  order.erase(std::unique(order.begin(), order.end(),
                          [](const auto& a, const auto& b) { return a.first == b.first; }),
              order.end());
  std::sort(order.begin(), order.end(),
            [](const auto& a, const auto& b) { return a.second < b.second; });
  all.clear();
  for (const auto& o : order) all.push_back(o.first);
}

/// Largest normal angle over the spoke edges (center, w) of a set of triangles that
/// all contain `center`. corners[i] are the triangle's positions with center first.
double max_spoke_angle(const std::vector<std::array<Index, 3>>& tris,
                       const std::vector<std::array<Eigen::Vector3d, 3>>& corners, Index center) {
  // The largest angle is the arccosine of the smallest cosine (a degenerate pair
  // counts as opposite normals, see spoke_cosine()).
  thread_local std::vector<Eigen::Vector3d> normal;
  normal.resize(tris.size());
  for (size_t i = 0; i < tris.size(); ++i)
    normal[i] = tri_normal(corners[i][0], corners[i][1], corners[i][2]);
  bool any = false;
  double lowest = 1.0;
  if (tris.size() <= kFewFaces) {
    for (size_t i = 0; i < tris.size(); ++i)
      for (size_t j = i + 1; j < tris.size(); ++j) {
        // shared spoke: a vertex other than center in both triangles
        bool share = false;
        for (Index a : tris[i])
          if (a != center && contains(tris[j], a)) share = true;
        if (!share) continue;
        any = true;
        lowest = std::min(lowest, spoke_cosine(normal[i], normal[j]));
      }
    return any ? std::acos(lowest) : 0.0;
  }
  // A large star: the triangles on each spoke, by sorting (spoke vertex, triangle); the
  // same pairs as above, so the same minimum.
  thread_local std::vector<std::pair<Index, size_t>> on_spoke;
  on_spoke.clear();
  for (size_t i = 0; i < tris.size(); ++i)
    for (Index a : tris[i])
      if (a != center) on_spoke.emplace_back(a, i);
  std::sort(on_spoke.begin(), on_spoke.end());
  for (size_t first = 0; first < on_spoke.size();) {
    size_t last = first + 1;
    while (last < on_spoke.size() && on_spoke[last].first == on_spoke[first].first) ++last;
    for (size_t i = first; i < last; ++i)
      for (size_t j = i + 1; j < last; ++j)
        if (on_spoke[i].second != on_spoke[j].second) {
          any = true;
          lowest = std::min(lowest,
                            spoke_cosine(normal[on_spoke[i].second], normal[on_spoke[j].second]));
        }
    first = last;
  }
  return any ? std::acos(lowest) : 0.0;
}

}  // namespace

const char* to_string(CollapseCheck check) {
  switch (check) {
    case CollapseCheck::Legal:
      return "legal";
    case CollapseCheck::NotAnEdge:
      return "not an edge";
    case CollapseCheck::Boundary:
      return "boundary rule";
    case CollapseCheck::Link:
      return "link condition";
    case CollapseCheck::NormalFlip:
      return "normal flip";
    case CollapseCheck::Dihedral:
      return "dihedral angle";
    case CollapseCheck::SurfaceFold:
      return "surface fold";
    case CollapseCheck::Locked:
      return "locked vertex";
  }
  return "?";
}

EditMesh::EditMesh(const Mesh& mesh) {
  const Index nv = mesh.num_vertices(), nf = mesh.num_faces();
  pos_.resize(static_cast<size_t>(nv));
  for (Index v = 0; v < nv; ++v) {
    pos_[v] = mesh.V.row(v).transpose();
    if (!pos_[v].allFinite())
      throw InputError("vertex " + std::to_string(v) + " has a non-finite coordinate");
  }
  faces_.resize(static_cast<size_t>(nf));
  star_.resize(static_cast<size_t>(nv));
  for (Index f = 0; f < nf; ++f) {
    for (int c = 0; c < 3; ++c) {
      const Index v = mesh.F(f, c);
      if (v < 0 || v >= nv)
        throw InputError("face " + std::to_string(f) + " has vertex index " + std::to_string(v) +
                         " out of range [0, " + std::to_string(nv) + ")");
      faces_[f][c] = v;
    }
    const auto& t = faces_[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InputError("face " + std::to_string(f) + " repeats a vertex");
    for (int c = 0; c < 3; ++c) star_[t[c]].push_back(f);
    for (int c = 0; c < 3; ++c) {
      // The faces of the edge so far: those around the end with the smaller star that
      // contain the other end.
      const Index a = t[c], b = t[(c + 1) % 3];
      const bool a_smaller = star_[a].size() <= star_[b].size();
      const Index other = a_smaller ? b : a;
      int on_edge = 0;
      for (Index g : star_[a_smaller ? a : b]) on_edge += contains(faces_[g], other);
      if (on_edge > 2)
        throw InputError("non-manifold edge (" + std::to_string(a) + ", " + std::to_string(b) +
                         ") has more than two faces");
    }
  }
  vertex_alive_.assign(static_cast<size_t>(nv), 1);
  face_alive_.assign(static_cast<size_t>(nf), 1);
  reference_normal_.resize(static_cast<size_t>(nf));
  for (Index f = 0; f < nf; ++f) {
    const auto& t = faces_[f];
    const Eigen::Vector3d n = tri_normal(pos_[t[0]], pos_[t[1]], pos_[t[2]]);
    reference_normal_[f] = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
  }
  input_surface_ = std::make_shared<const InputSurface>(mesh);
}

Index EditMesh::count_alive_vertices() const {
  return static_cast<Index>(std::count(vertex_alive_.begin(), vertex_alive_.end(), 1));
}

Index EditMesh::count_alive_faces() const {
  return static_cast<Index>(std::count(face_alive_.begin(), face_alive_.end(), 1));
}

void EditMesh::faces_around(Index v, std::vector<Index>& out) const {
  out.clear();
  for (Index f : star_[v])
    if (face_alive_[f]) out.push_back(f);
}

std::vector<Index> EditMesh::neighbors(Index v) const {
  std::vector<Index> result;
  neighbors(v, result);
  return result;
}

void EditMesh::neighbors(Index v, std::vector<Index>& out) const {
  out.clear();
  const bool few = star_[v].size() <= kFewFaces;
  for (Index f : star_[v]) {
    if (!face_alive_[f]) continue;
    for (Index w : faces_[f])
      if (w != v && (!few || std::find(out.begin(), out.end(), w) == out.end())) out.push_back(w);
  }
  if (!few) distinct_in_order(out);
}

int EditMesh::edge_face_count(Index u, Index v) const {
  if (u == v || u < 0 || v < 0 || u >= vertex_capacity() || v >= vertex_capacity()) return 0;
  if (!vertex_alive_[u] || !vertex_alive_[v]) return 0;
  int count = 0;
  for (Index f : star_[u])
    if (face_alive_[f] && contains(faces_[f], v)) ++count;
  return count;
}

bool EditMesh::is_boundary_vertex(Index v) const {
  // v is on the boundary iff some spoke (v, w) has exactly one face.
  if (star_[v].size() > kFewFaces) {
    thread_local std::vector<Index> ends;  // each spoke's far end, once per face on it
    ends.clear();
    for (Index f : star_[v]) {
      if (!face_alive_[f]) continue;
      for (Index w : faces_[f])
        if (w != v) ends.push_back(w);
    }
    std::sort(ends.begin(), ends.end());
    for (size_t i = 0; i < ends.size(); ++i)
      if ((i == 0 || ends[i - 1] != ends[i]) && (i + 1 == ends.size() || ends[i + 1] != ends[i]))
        return true;
    return false;
  }
  thread_local std::vector<std::pair<Index, int>> spokes;
  spokes.clear();
  for (Index f : star_[v]) {
    if (!face_alive_[f]) continue;
    for (Index w : faces_[f]) {
      if (w == v) continue;
      auto it =
          std::find_if(spokes.begin(), spokes.end(), [w](const auto& s) { return s.first == w; });
      if (it == spokes.end())
        spokes.emplace_back(w, 1);
      else
        ++it->second;
    }
  }
  for (const auto& s : spokes)
    if (s.second == 1) return true;
  return false;
}

bool EditMesh::boundary_rule_ok(Index u, Index v) const {
  if (is_boundary_vertex(u) && is_boundary_vertex(v)) return is_boundary_edge(u, v);
  return true;
}

bool EditMesh::link_condition_ok(Index u, Index v) const {
  thread_local std::vector<Index> nu, nv, opposite;  // no allocation per check
  neighbors(u, nu);
  neighbors(v, nv);
  // Opposite vertices of the faces on the edge.
  opposite.clear();
  for (Index f : star_[u]) {
    if (!face_alive_[f] || !contains(faces_[f], v)) continue;
    for (Index w : faces_[f])
      if (w != u && w != v) opposite.push_back(w);
  }
  if (opposite.empty()) return false;
  int common = 0;
  if (nu.size() + nv.size() <= 2 * kFewFaces) {
    for (Index w : nu) {
      if (w == v) continue;
      if (std::find(nv.begin(), nv.end(), w) != nv.end()) {
        ++common;
        if (std::find(opposite.begin(), opposite.end(), w) == opposite.end()) return false;
      }
    }
  } else {  // a high-valence end: the same count by binary searches in sorted copies
    thread_local std::vector<Index> sorted_v;
    sorted_v.assign(nv.begin(), nv.end());
    std::sort(sorted_v.begin(), sorted_v.end());
    std::sort(opposite.begin(), opposite.end());
    for (Index w : nu) {
      if (w == v || !std::binary_search(sorted_v.begin(), sorted_v.end(), w)) continue;
      ++common;
      if (!std::binary_search(opposite.begin(), opposite.end(), w)) return false;
    }
  }
  if (common != static_cast<int>(opposite.size())) return false;
  // Degeneracy guard: the merged vertex must keep 3 neighbours inside, 2 on the
  // boundary, which keeps a tetrahedron or a lone triangle from collapsing away.
  // Together with the link condition and the boundary rule this keeps every other
  // vertex manifold too, and it reads only the stars of u and v, so partitions that
  // share no vertex can run concurrently (§3.1.4).
  const bool merged_boundary = is_boundary_vertex(u) || is_boundary_vertex(v);
  const int merged_valence = static_cast<int>(nu.size() + nv.size()) - common - 2;
  if (merged_valence < (merged_boundary ? 2 : 3)) return false;
  return true;
}

bool EditMesh::normals_ok(Index u, Index v, const Eigen::Vector3d& p) const {
  for (Index center : {u, v}) {
    const Index other = center == u ? v : u;
    for (Index f : star_[center]) {
      if (!face_alive_[f] || contains(faces_[f], other)) continue;
      const auto& t = faces_[f];
      std::array<Eigen::Vector3d, 3> x = {pos_[t[0]], pos_[t[1]], pos_[t[2]]};
      const Eigen::Vector3d n0 = tri_normal(x[0], x[1], x[2]);
      x[corner_of(t, center)] = p;
      const Eigen::Vector3d n1 = tri_normal(x[0], x[1], x[2]);
      if (degenerate(n1, x[0], x[1], x[2])) return false;
      if (n0.norm() > 0 && n0.dot(n1) <= 0) return false;
      // Nor against the face's orientation in the input: small turns add up.
      if (reference_normal_[f].dot(n1) <= 0) return false;
    }
  }
  return true;
}

bool EditMesh::surface_ok(Index u, Index v, const Eigen::Vector3d& p, double min_cosine) const {
  for (Index center : {u, v}) {
    if (pos_[center] == p) continue;  // its triangles keep their place
    const Index other = center == u ? v : u;
    for (Index f : star_[center]) {
      if (!face_alive_[f] || contains(faces_[f], other)) continue;
      const auto& t = faces_[f];
      std::array<Eigen::Vector3d, 3> x = {pos_[t[0]], pos_[t[1]], pos_[t[2]]};
      x[corner_of(t, center)] = p;
      // Face f of the kernel is face f of the input, which it has not moved far from.
      // Negated so that a NaN (degenerate triangle or surface normal) refuses too.
      if (!(input_surface_->facing(x[0], x[1], x[2], f) > min_cosine)) return false;
    }
  }
  return true;
}

bool EditMesh::dihedral_ok(Index u, Index v, const Eigen::Vector3d& p, double max_degrees) const {
  const double limit = max_degrees * M_PI / 180.0;
  // Before: spoke angles around u and around v.
  double before = 0.0;
  thread_local std::vector<std::array<Index, 3>> tris;
  thread_local std::vector<std::array<Eigen::Vector3d, 3>> corners;
  for (Index center : {u, v}) {
    tris.clear();
    corners.clear();
    for (Index f : star_[center]) {
      if (!face_alive_[f]) continue;
      const auto& t = faces_[f];
      tris.push_back(t);
      corners.push_back({pos_[t[0]], pos_[t[1]], pos_[t[2]]});
    }
    before = std::max(before, max_spoke_angle(tris, corners, center));
  }
  // After: the merged star, with v renamed u and both at p.
  tris.clear();
  corners.clear();
  for (Index center : {u, v}) {
    const Index other = center == u ? v : u;
    for (Index f : star_[center]) {
      if (!face_alive_[f] || contains(faces_[f], other)) continue;
      auto t = faces_[f];
      std::array<Eigen::Vector3d, 3> x = {pos_[t[0]], pos_[t[1]], pos_[t[2]]};
      const int c = corner_of(t, center);
      x[c] = p;
      t[c] = u;
      tris.push_back(t);
      corners.push_back(x);
    }
  }
  const double after = max_spoke_angle(tris, corners, u);
  return after <= limit || after <= before + 1e-12;
}

void EditMesh::set_locked(Index v) {
  SPECSIMP_ASSERT(v >= 0 && v < vertex_capacity(), "set_locked: vertex out of range");
  if (locked_.empty()) locked_.assign(pos_.size(), 0);
  locked_[v] = 1;
}

bool EditMesh::orient_for_locks(Index& u, Index& v, double& alpha) const {
  const bool lu = locked(u), lv = locked(v);
  if (lu && lv) return false;
  if (lv) std::swap(u, v);
  if (lu || lv) alpha = 0.0;
  return true;
}

CollapseCheck EditMesh::check_collapse(Index u, Index v, double alpha,
                                       const LegalityOptions& options) const {
  return check_collapse_at(u, v, alpha, merged_position(u, v, alpha), options);
}

CollapseCheck EditMesh::check_collapse_at(Index u, Index v, double alpha,
                                          const Eigen::Vector3d& at,
                                          const LegalityOptions& options) const {
  const CollapseCheck topology = check_topology(u, v, options);
  return topology == CollapseCheck::Legal ? check_placement_at(u, v, alpha, at, options)
                                          : topology;
}

CollapseCheck EditMesh::check_topology(Index u, Index v, const LegalityOptions& options) const {
  if (!is_edge(u, v)) return CollapseCheck::NotAnEdge;
  if (locked(v)) return CollapseCheck::Locked;
  if (options.check_boundary && !boundary_rule_ok(u, v)) return CollapseCheck::Boundary;
  if (!link_condition_ok(u, v)) return CollapseCheck::Link;
  return CollapseCheck::Legal;
}

CollapseCheck EditMesh::check_placement(Index u, Index v, double alpha,
                                        const LegalityOptions& options) const {
  return check_placement_at(u, v, alpha, merged_position(u, v, alpha), options);
}

CollapseCheck EditMesh::check_placement_at(Index u, Index v, double alpha,
                                           const Eigen::Vector3d& p,
                                           const LegalityOptions& options) const {
  if (!locks_allow(u, v, alpha)) return CollapseCheck::Locked;
  if (options.check_normals && !normals_ok(u, v, p)) return CollapseCheck::NormalFlip;
  if (options.check_dihedral && !dihedral_ok(u, v, p, options.max_dihedral_degrees))
    return CollapseCheck::Dihedral;
  if (options.check_input_surface && !surface_ok(u, v, p, options.min_surface_cosine))
    return CollapseCheck::SurfaceFold;
  return CollapseCheck::Legal;
}

CollapseRecord EditMesh::collapse(Index u, Index v, double alpha) {
  return collapse_at(u, v, alpha, merged_position(u, v, alpha));
}

CollapseRecord EditMesh::collapse_at(Index u, Index v, double alpha, const Eigen::Vector3d& p) {
  SPECSIMP_ASSERT(is_edge(u, v), "collapse of a non-edge");
  SPECSIMP_ASSERT(locks_allow(u, v, alpha), "collapse removes or moves a locked vertex");
  CollapseRecord rec;
  rec.u = u;
  rec.v = v;
  rec.alpha = alpha;
  rec.old_u = pos_[u];
  rec.old_star_u = star_[u];
  for (Index f : star_[v]) {
    if (!face_alive_[f]) continue;
    auto& t = faces_[f];
    if (contains(t, u)) {
      face_alive_[f] = 0;
      rec.removed_faces.push_back(f);
    } else {
      t[corner_of(t, v)] = u;
      rec.moved_faces.push_back(f);
    }
  }
  std::vector<Index> new_star;
  new_star.reserve(star_[u].size() + rec.moved_faces.size());
  for (Index f : star_[u])
    if (face_alive_[f]) new_star.push_back(f);
  new_star.insert(new_star.end(), rec.moved_faces.begin(), rec.moved_faces.end());
  star_[u].swap(new_star);
  vertex_alive_[v] = 0;
  if (!locked(u)) pos_[u] = p;  // p is u's position (alpha 0) but for the sign of a zero
  return rec;
}

std::optional<CollapseRecord> EditMesh::try_collapse(Index u, Index v, double alpha,
                                                     const LegalityOptions& options,
                                                     CollapseCheck* why) {
  const CollapseCheck check = check_collapse(u, v, alpha, options);
  if (why) *why = check;
  if (check != CollapseCheck::Legal) return std::nullopt;
  return collapse(u, v, alpha);
}

void EditMesh::undo(const CollapseRecord& rec) {
  const Index u = rec.u, v = rec.v;
  SPECSIMP_ASSERT(vertex_alive_[u] && !vertex_alive_[v], "undo of a collapse not applied");
  pos_[u] = rec.old_u;
  for (Index f : rec.moved_faces) {
    auto& t = faces_[f];
    t[corner_of(t, u)] = v;
  }
  for (Index f : rec.removed_faces) face_alive_[f] = 1;
  star_[u] = rec.old_star_u;
  vertex_alive_[v] = 1;
}

bool EditMesh::validate(std::string* why) const {
  auto fail = [why](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  const Index nv = vertex_capacity(), nf = face_capacity();
  std::unordered_map<uint64_t, std::vector<Index>> edge_faces;
  std::vector<std::array<Index, 3>> sorted_tris;
  for (Index f = 0; f < nf; ++f) {
    if (!face_alive_[f]) continue;
    const auto& t = faces_[f];
    for (int c = 0; c < 3; ++c) {
      if (t[c] < 0 || t[c] >= nv) return fail("face " + std::to_string(f) + " index out of range");
      if (!vertex_alive_[t[c]])
        return fail("face " + std::to_string(f) + " uses dead vertex " + std::to_string(t[c]));
      const auto& s = star_[t[c]];
      if (std::find(s.begin(), s.end(), f) == s.end())
        return fail("face " + std::to_string(f) + " missing from star of " + std::to_string(t[c]));
      edge_faces[edge_key(t[c], t[(c + 1) % 3])].push_back(f);
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      return fail("face " + std::to_string(f) + " repeats a vertex");
    auto s = t;
    std::sort(s.begin(), s.end());
    sorted_tris.push_back(s);
  }
  std::sort(sorted_tris.begin(), sorted_tris.end());
  if (std::adjacent_find(sorted_tris.begin(), sorted_tris.end()) != sorted_tris.end())
    return fail("duplicate faces");
  for (const auto& [key, fs] : edge_faces) {
    const Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xffffffffu);
    const std::string name = "edge (" + std::to_string(a) + ", " + std::to_string(b) + ")";
    if (fs.size() > 2) return fail(name + " has more than two faces");
    if (fs.size() == 2) {
      // Orientation: one face has a->b, the other b->a.
      auto dir = [&](Index f) {
        const auto& t = faces_[f];
        const int c = corner_of(t, a);
        return t[(c + 1) % 3] == b;
      };
      if (dir(fs[0]) == dir(fs[1])) return fail(name + " has inconsistently oriented faces");
    }
  }
  std::vector<Index> around, fan;
  for (Index v = 0; v < nv; ++v) {
    if (!vertex_alive_[v]) continue;
    if (!pos_[v].allFinite()) return fail("vertex " + std::to_string(v) + " not finite");
    faces_around(v, around);
    if (around.empty()) return fail("vertex " + std::to_string(v) + " has no face");
    for (Index f : around)
      if (!contains(faces_[f], v))
        return fail("star of " + std::to_string(v) + " lists face " + std::to_string(f) +
                    " without it");
    // One fan: the faces around v joined through the edges (v, w) they share.
    const Index fans = detail::vertex_fans_of([this](Index f, int c) { return faces_[f][c]; }, v,
                                              around.data(), static_cast<Index>(around.size()), fan,
                                              [](Index, Index) { return true; });
    if (fans != 1) return fail("vertex " + std::to_string(v) + " is non-manifold (several fans)");
  }
  return true;
}

Mesh EditMesh::to_mesh(std::vector<Index>* old_to_new) const {
  std::vector<Index> map(pos_.size(), -1);
  Index n = 0;
  for (Index v = 0; v < vertex_capacity(); ++v)
    if (vertex_alive_[v]) map[v] = n++;
  Mesh m;
  m.V.resize(n, 3);
  for (Index v = 0; v < vertex_capacity(); ++v)
    if (map[v] >= 0) m.V.row(map[v]) = pos_[v].transpose();
  m.F.resize(count_alive_faces(), 3);
  Index k = 0;
  for (Index f = 0; f < face_capacity(); ++f)
    if (face_alive_[f]) {
      for (int c = 0; c < 3; ++c) m.F(k, c) = map[faces_[f][c]];
      ++k;
    }
  if (old_to_new) old_to_new->swap(map);
  return m;
}

}  // namespace specsimp
