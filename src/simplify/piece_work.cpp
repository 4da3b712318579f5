// SPDX-License-Identifier: GPL-3.0-or-later
// The state of a piece at a level and the helpers that build it (piece_work.h).
#include "piece_work.h"

#include <algorithm>

namespace specsimp::detail {

Graph compact_graph(const EditMesh& mesh, std::vector<Index>& alive) {
  alive.clear();
  std::vector<int> local(static_cast<size_t>(mesh.vertex_capacity()), -1);
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)
    if (mesh.vertex_alive(v)) {
      local[v] = static_cast<int>(alive.size());
      alive.push_back(v);
    }
  Graph g;
  g.xadj.push_back(0);
  for (Index v : alive) {
    std::vector<Index> nb = mesh.neighbors(v);
    std::vector<int> loc;
    for (Index w : nb) loc.push_back(local[w]);
    std::sort(loc.begin(), loc.end());
    g.adjncy.insert(g.adjncy.end(), loc.begin(), loc.end());
    g.xadj.push_back(static_cast<int>(g.adjncy.size()));
  }
  return g;
}

Mesh piece_submesh(const EditMesh& mesh, const PieceWork& work, std::vector<int>& slot_to_local) {
  const auto& verts = work.vertices;
  slot_to_local.assign(verts.size(), -1);
  std::vector<Eigen::Vector3i> tris;
  tris.reserve(work.faces.size());
  int n = 0;
  for (Index f : work.faces) {
    if (!mesh.face_alive(f)) continue;
    Eigen::Vector3i t;
    for (int c = 0; c < 3; ++c) {
      const auto s = static_cast<size_t>(
          std::lower_bound(verts.begin(), verts.end(), mesh.face(f)[c]) - verts.begin());
      if (slot_to_local[s] < 0) slot_to_local[s] = n++;
      t[c] = slot_to_local[s];
    }
    tris.push_back(t);
  }
  Mesh sub;
  sub.V.resize(n, 3);
  sub.F.resize(static_cast<Index>(tris.size()), 3);
  for (size_t i = 0; i < verts.size(); ++i)
    if (slot_to_local[i] >= 0) sub.V.row(slot_to_local[i]) = mesh.position(verts[i]).transpose();
  for (size_t i = 0; i < tris.size(); ++i) sub.F.row(static_cast<Index>(i)) = tris[i];
  return sub;
}

Index distribute(const std::vector<PieceWork*>& works, Index needed) {
  Index given = 0;
  while (needed > given) {
    std::vector<PieceWork*> open;
    for (PieceWork* w : works)
      if (!w->exhausted && w->alive - (w->budget - w->done) > w->floor) open.push_back(w);
    if (open.empty()) break;
    const Index share = std::max<Index>(1, (needed - given) / static_cast<Index>(open.size()));
    bool progressed = false;
    for (PieceWork* w : open) {
      if (given >= needed) break;
      const Index capacity = w->alive - (w->budget - w->done) - w->floor;
      const Index take = std::min({share, capacity, needed - given});
      if (take <= 0) continue;
      w->budget += take;
      given += take;
      progressed = true;
    }
    if (!progressed) break;
  }
  return given;
}

}  // namespace specsimp::detail
