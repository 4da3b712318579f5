// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/errors.h>
#include <specsimp/mesh.h>

#include "topology.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>

namespace specsimp {
namespace {

using detail::DisjointSets;
using detail::edge_key;

/// Per undirected edge: number of faces and signed direction count.
struct EdgeUse {
  int faces = 0;
  int forward = 0;   // times used as (min -> max)
  int backward = 0;  // times used as (max -> min)
};

/// Every undirected edge (key edge_key(a, b)) with its uses, ordered by key: a counting
/// sort of the face sides by their smaller vertex, then by the larger one (O(#faces),
/// no hashing: 1M-vertex meshes are checked twice before simplifying).
std::vector<std::pair<uint64_t, EdgeUse>> edge_uses(const Mesh& mesh) {
  const Index nf = mesh.num_faces(), n = mesh.num_vertices();
  detail::check_face_indices(mesh);
  std::vector<Index> start(static_cast<size_t>(n) + 1, 0);
  for (Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) ++start[std::min(mesh.F(f, c), mesh.F(f, (c + 1) % 3)) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  // (larger vertex, used from the smaller one to the larger) per side, by smaller vertex
  std::vector<std::pair<Index, bool>> sides(static_cast<size_t>(start[n]));
  std::vector<Index> cursor(start.begin(), start.end() - 1);
  for (Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const Index a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      sides[cursor[std::min(a, b)]++] = {std::max(a, b), a < b};
    }
  std::vector<std::pair<uint64_t, EdgeUse>> uses;
  uses.reserve(static_cast<size_t>(nf) * 3 / 2 + 1);
  for (Index v = 0; v < n; ++v) {
    const auto first = sides.begin() + start[v], last = sides.begin() + start[v + 1];
    std::sort(first, last);
    for (auto it = first; it != last;) {
      EdgeUse use;
      const Index w = it->first;
      for (; it != last && it->first == w; ++it) {
        ++use.faces;
        ++(it->second ? use.forward : use.backward);
      }
      uses.emplace_back(edge_key(v, w), use);
    }
  }
  return uses;
}

}  // namespace

double face_area(const Mesh& mesh, Index f) {
  const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                        c = mesh.V.row(mesh.F(f, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}

double surface_area(const Mesh& mesh) {
  double area = 0.0;
  for (Index f = 0; f < mesh.num_faces(); ++f) area += face_area(mesh, f);
  return area;
}

std::vector<Index> component_labels(const Mesh& mesh, Index* num_components) {
  DisjointSets sets(mesh.num_vertices());
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    sets.unite(mesh.F(f, 0), mesh.F(f, 1));
    sets.unite(mesh.F(f, 1), mesh.F(f, 2));
  }
  std::vector<Index> label(static_cast<size_t>(mesh.num_vertices()), -1);
  std::vector<Index> root_label(static_cast<size_t>(mesh.num_vertices()), -1);
  Index count = 0;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    Index r = sets.find(v);
    if (root_label[r] < 0) root_label[r] = count++;
    label[v] = root_label[r];
  }
  if (num_components) *num_components = count;
  return label;
}

Index count_components(const Mesh& mesh) {
  Index n = 0;
  component_labels(mesh, &n);
  return n;
}

Index count_boundary_loops(const Mesh& mesh) {
  const auto uses = edge_uses(mesh);
  DisjointSets sets(mesh.num_vertices());
  std::vector<char> on_boundary(static_cast<size_t>(mesh.num_vertices()), 0);
  for (const auto& [key, use] : uses) {
    if (use.faces != 1) continue;
    Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xffffffffu);
    sets.unite(a, b);
    on_boundary[a] = on_boundary[b] = 1;
  }
  Index loops = 0;
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    if (on_boundary[v] && sets.find(v) == v) ++loops;
  return loops;
}

MeshStats mesh_stats(const Mesh& mesh) {
  MeshStats s;
  s.vertices = mesh.num_vertices();
  s.faces = mesh.num_faces();
  const auto uses = edge_uses(mesh);
  s.edges = static_cast<Index>(uses.size());

  std::vector<char> referenced(static_cast<size_t>(s.vertices), 0);
  for (Index f = 0; f < s.faces; ++f)
    for (int c = 0; c < 3; ++c) referenced[mesh.F(f, c)] = 1;
  for (char r : referenced) s.unreferenced_vertices += r ? 0 : 1;

  for (const auto& [key, use] : uses) {
    if (use.faces == 1) ++s.boundary_edges;
    if (use.faces > 2) {
      ++s.non_manifold_edges;
      const Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xffffffffu);
      if (s.first_non_manifold_edge[0] < 0 ||
          std::make_pair(a, b) <
              std::make_pair(s.first_non_manifold_edge[0], s.first_non_manifold_edge[1])) {
        s.first_non_manifold_edge[0] = a;
        s.first_non_manifold_edge[1] = b;
      }
    }
    if (use.faces == 2 && use.forward != 1) s.oriented = false;
    if (use.faces > 2) s.oriented = false;
  }

  // Non-manifold vertices: the faces around a vertex must form one fan, i.e. be
  // connected through edges incident to the vertex.
  const detail::VertexFaces vf = detail::vertex_faces(mesh);
  std::vector<Index> fan;
  for (Index v = 0; v < s.vertices; ++v) {
    if (vf.size(v) < 2) continue;
    const Index fans = detail::vertex_fans(mesh, v, vf.begin(v), vf.size(v), fan);
    if (fans > 1) {
      if (s.non_manifold_vertices == 0) s.first_non_manifold_vertex = v;
      ++s.non_manifold_vertices;
    }
  }
  s.manifold = s.non_manifold_edges == 0 && s.non_manifold_vertices == 0;

  // Components, boundary loops, Euler characteristic and genus per component.
  std::vector<Index> label = component_labels(mesh, &s.components);
  s.components -= s.unreferenced_vertices;  // isolated vertices are not components
  {
    const Index nc = s.components + s.unreferenced_vertices;
    std::vector<long> chi(static_cast<size_t>(nc), 0), loops(static_cast<size_t>(nc), 0);
    for (Index v = 0; v < s.vertices; ++v)
      if (referenced[v]) ++chi[label[v]];
    for (Index f = 0; f < s.faces; ++f) ++chi[label[mesh.F(f, 0)]];
    for (const auto& [key, use] : uses) --chi[label[static_cast<Index>(key >> 32)]];
    // Boundary loops per component.
    DisjointSets sets(s.vertices);
    std::vector<char> on_boundary(static_cast<size_t>(s.vertices), 0);
    for (const auto& [key, use] : uses)
      if (use.faces == 1) {
        Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xffffffffu);
        sets.unite(a, b);
        on_boundary[a] = on_boundary[b] = 1;
      }
    for (Index v = 0; v < s.vertices; ++v)
      if (on_boundary[v] && sets.find(v) == v) {
        ++loops[label[v]];
        ++s.boundary_loops;
      }
    long total_chi = 0, genus = 0;
    std::vector<char> seen(static_cast<size_t>(nc), 0);
    for (Index v = 0; v < s.vertices; ++v) {
      if (!referenced[v] || seen[label[v]]) continue;
      seen[label[v]] = 1;
      total_chi += chi[label[v]];
      genus += (2 - chi[label[v]] - loops[label[v]]) / 2;
    }
    s.euler_characteristic = static_cast<int>(total_chi);
    s.genus = static_cast<int>(genus);
  }
  // A consistently oriented manifold is orientable; only otherwise is a copy oriented
  // to find out (this keeps the pass off simplify()'s set-up on ordinary input).
  if (s.manifold && !s.oriented) {
    Mesh copy = mesh;
    s.orientable = orient_consistently(copy) >= 0;
  } else {
    s.orientable = s.manifold;
  }
  s.genus_defined = s.manifold && s.orientable;

  s.area = surface_area(mesh);
  if (s.vertices > 0) {
    s.bbox_min = mesh.V.colwise().minCoeff().transpose();
    s.bbox_max = mesh.V.colwise().maxCoeff().transpose();
  }
  return s;
}

Index orient_consistently(Mesh& mesh) {
  const detail::FaceOrientation o = detail::orient_faces(mesh);
  return o.orientable() ? o.apply(mesh) : -1;
}

std::string describe_non_manifold(const MeshStats& stats) {
  if (stats.manifold) return "";
  std::string where;
  if (stats.first_non_manifold_edge[0] >= 0)
    where = "; e.g. edge (" + std::to_string(stats.first_non_manifold_edge[0]) + ", " +
            std::to_string(stats.first_non_manifold_edge[1]) + ") has more than two faces";
  else if (stats.first_non_manifold_vertex >= 0)
    where = "; e.g. vertex " + std::to_string(stats.first_non_manifold_vertex) +
            " joins separate fans of faces";
  return "mesh is not manifold (" + std::to_string(stats.non_manifold_edges) +
         " non-manifold edges, " + std::to_string(stats.non_manifold_vertices) +
         " non-manifold vertices" + where + ")";
}

int scale_exponent(const Mesh& mesh) {
  if (mesh.V.rows() == 0 || !mesh.V.allFinite()) return 0;
  // Halves, so that the extent of coordinates near +-DBL_MAX does not overflow.
  const Eigen::RowVector3d lo = mesh.V.colwise().minCoeff() * 0.5;
  const Eigen::RowVector3d hi = mesh.V.colwise().maxCoeff() * 0.5;
  const double half_extent = (hi - lo).maxCoeff();
  const double magnitude = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
  const double size = half_extent > 0.0 ? half_extent : magnitude;
  if (!(size > 0.0)) return 0;
  int p = 0;
  std::frexp(size, &p);  // size = m 2^p, m in [0.5, 1): 2^(1-p) (2 size) lies in [1, 2)
  int e = -p;
  // A small mesh far from the origin: keep its coordinates below 2^200 after scaling, so
  // that products of positions (plane offsets, their squares) stay in range.
  int q = 0;
  std::frexp(magnitude, &q);  // half the largest magnitude: below 2^q
  return std::min(e, 199 - q);
}

int working_scale_exponent(const Mesh& mesh) {
  const int e = scale_exponent(mesh);
  return std::abs(e) > kWorkingScaleWindow ? e : 0;
}

void scale_by_power_of_two(Mesh& mesh, int e) {
  if (e == 0) return;
  mesh.V = mesh.V.unaryExpr([e](double x) { return std::ldexp(x, e); }).eval();
}

double normalize_unit_area(Mesh& mesh) {
  // At the library's scale first (exact), so that the area neither under- nor overflows.
  const int e = scale_exponent(mesh);
  scale_by_power_of_two(mesh, e);
  const double area = surface_area(mesh);
  if (!(area > 0.0) || !std::isfinite(area))
    throw InputError("mesh has zero or non-finite surface area; cannot normalise to unit area");
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d c =
        (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2)))
            .transpose() /
        3.0;
    centroid += face_area(mesh, f) * c;
  }
  centroid /= area;
  const double scale = 1.0 / std::sqrt(area);
  mesh.V = ((mesh.V.rowwise() - centroid.transpose()) * scale).eval();
  return std::ldexp(scale, e);
}

Index far_outlier_vertex(const Mesh& mesh, double* ratio) {
  const Index nf = mesh.num_faces(), nv = mesh.num_vertices();
  if (ratio) *ratio = 0.0;
  if (nf == 0 || nv == 0) return -1;
  std::vector<double> lengths;
  lengths.reserve(static_cast<std::size_t>(3 * nf));
  double longest = -1.0;
  Index a = -1, b = -1;
  for (Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const Index u = mesh.F(f, c), v = mesh.F(f, (c + 1) % 3);
      const double l = (mesh.V.row(u) - mesh.V.row(v)).norm();
      lengths.push_back(l);
      if (l > longest) longest = l, a = u, b = v;
    }
  const auto middle = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
  std::nth_element(lengths.begin(), middle, lengths.end());
  const double median = *middle;
  if (!(median > 0.0)) return -1;  // degenerate meshes are reported by their own checks
  if (ratio) *ratio = longest / median;
  if (!(longest > kFarOutlierEdgeRatio * median)) return -1;
  Eigen::Vector3d centre;
  std::vector<double> axis(static_cast<std::size_t>(nv));
  for (int k = 0; k < 3; ++k) {
    for (Index v = 0; v < nv; ++v) axis[static_cast<std::size_t>(v)] = mesh.V(v, k);
    const auto mid = axis.begin() + static_cast<std::ptrdiff_t>(axis.size() / 2);
    std::nth_element(axis.begin(), mid, axis.end());
    centre[k] = *mid;
  }
  const double da = (mesh.V.row(a).transpose() - centre).norm();
  const double db = (mesh.V.row(b).transpose() - centre).norm();
  return da >= db ? a : b;
}

void check_far_outlier(const Mesh& mesh, const std::vector<Index>& file_to_mesh) {
  double ratio = 0.0;
  const Index v = far_outlier_vertex(mesh, &ratio);
  if (v < 0) return;
  Index shown = v;
  for (std::size_t i = 0; i < file_to_mesh.size(); ++i)
    if (file_to_mesh[i] == v) {
      shown = static_cast<Index>(i);
      break;
    }
  char buffer[240];
  std::snprintf(buffer, sizeof buffer,
                "vertex %d%s at (%.6g, %.6g, %.6g) is far from the rest of the mesh (an edge %.3g "
                "times the median edge length): its geometry cannot be computed in double "
                "precision (a stray vertex?)",
                static_cast<int>(shown), file_to_mesh.empty() ? "" : " of the file", mesh.V(v, 0),
                mesh.V(v, 1), mesh.V(v, 2), ratio);
  throw InputError(buffer);
}

namespace detail {

FaceOrientation orient_faces(const Mesh& mesh) {
  const Index nf = mesh.num_faces();
  FaceOrientation o;
  // The faces of the edge (a, b) are the faces around one end that contain the other;
  // edge_faces() searches the end with fewer faces, in increasing face order.
  const VertexFaces vf = vertex_faces(mesh);
  auto contains = [&mesh](Index g, Index b) {
    return mesh.F(g, 0) == b || mesh.F(g, 1) == b || mesh.F(g, 2) == b;
  };
  auto edge_faces = [&](Index a, Index b, std::array<Index, 3>& out) {
    if (vf.size(b) < vf.size(a)) std::swap(a, b);
    int n = 0;
    for (const Index* g = vf.begin(a); g != vf.end(a) && n < 3; ++g)
      if (contains(*g, b)) out[n++] = *g;
    return n;
  };
  std::array<Index, 3> on_edge;
  for (Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c)
      if (edge_faces(mesh.F(f, c), mesh.F(f, (c + 1) % 3), on_edge) > 2) {
        o.manifold = false;
        return o;
      }
  // Corner c of face g as the walk has turned it (a flip swaps corners 1 and 2).
  o.flip.assign(static_cast<size_t>(nf), 0);
  auto corner = [&](Index g, int c) { return mesh.F(g, o.flip[g] ? (3 - c) % 3 : c); };
  auto traverses = [&](Index g, Index a, Index b) {  // the directed edge a -> b
    for (int c = 0; c < 3; ++c)
      if (corner(g, c) == a && corner(g, (c + 1) % 3) == b) return true;
    return false;
  };
  o.component.assign(static_cast<size_t>(nf), -1);
  std::vector<Index> queue;
  for (Index start = 0; start < nf; ++start) {
    if (o.component[start] >= 0) continue;
    const Index id = static_cast<Index>(o.first_face.size());
    o.first_face.push_back(start);
    o.faces.push_back(0);
    std::vector<uint64_t>& seam = o.seam.emplace_back();
    o.component[start] = id;
    queue.assign(1, start);
    for (size_t head = 0; head < queue.size(); ++head) {
      const Index f = queue[head];
      ++o.faces[id];
      for (int c = 0; c < 3; ++c) {
        const Index a = corner(f, c), b = corner(f, (c + 1) % 3);
        const int n = edge_faces(a, b, on_edge);
        for (int i = 0; i < n; ++i) {
          const Index g = on_edge[i];
          if (g == f) continue;
          // Consistent neighbours traverse the shared edge in opposite directions.
          const bool agrees = traverses(g, b, a);
          if (o.component[g] >= 0) {
            if (!agrees) seam.push_back(edge_key(a, b));
            continue;
          }
          o.flip[g] = !agrees;
          o.component[g] = id;
          queue.push_back(g);
        }
      }
    }
    std::sort(seam.begin(), seam.end());
    seam.erase(std::unique(seam.begin(), seam.end()), seam.end());
  }
  return o;
}

}  // namespace detail

}  // namespace specsimp
