// SPDX-License-Identifier: GPL-3.0-or-later
// QEM baseline: CGAL's Garland-Heckbert plane-quadric edge collapse, with the
// projection P tracked through its collapses.
#include "baselines.h"

#include <specsimp/edit_mesh.h>
#include <specsimp/errors.h>
#include <specsimp/input_surface.h>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Edge_collapse_visitor_base.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_filter.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

namespace specsimp::detail {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using VertexIndex = SurfaceMesh::Vertex_index;
namespace SMS = CGAL::Surface_mesh_simplification;

Eigen::Vector3d to_eigen(const Kernel::Point_3& p) { return {p.x(), p.y(), p.z()}; }

/// Locked vertices (SimplifyOptions::keep) by CGAL vertex: the vertex that holds a kept
/// input vertex's position and row of P. CGAL chooses which end of an edge survives, so
/// a kept vertex may live on in its neighbour, which takes its place exactly.
struct Locks {
  std::vector<char> locked;  ///< per CGAL vertex (empty: none)
  bool operator()(VertexIndex v) const { return !locked.empty() && locked[v.idx()] != 0; }
};

/// Records every collapse in the projection tracker. The merged vertex is placed at the
/// quadric optimum, in general off the edge; its P row takes the weights of the point
/// of the edge closest to it (u' = (1 - alpha) u + alpha v, alpha clamped to [0, 1]).
/// A collapse at a locked end (LockedPlacement) takes that end's row as it is.
struct TrackingVisitor : SMS::Edge_collapse_visitor_base<SurfaceMesh> {
  SurfaceMesh* sm = nullptr;
  ProjectionTracker* tracker = nullptr;
  ProgressEvery* progress = nullptr;
  Locks* locks = nullptr;

  template <class Profile>
  void OnCollapsed(const Profile& profile, VertexIndex kept) {
    const bool kept_v0 = kept == profile.v0();
    const VertexIndex gone = kept_v0 ? profile.v1() : profile.v0();
    const Eigen::Vector3d a = to_eigen(kept_v0 ? profile.p0() : profile.p1());
    const Eigen::Vector3d b = to_eigen(kept_v0 ? profile.p1() : profile.p0());
    const Eigen::Vector3d p = to_eigen(sm->point(kept));
    const double len2 = (b - a).squaredNorm();
    CollapseRecord record;
    record.u = static_cast<Index>(kept.idx());
    record.v = static_cast<Index>(gone.idx());
    record.alpha = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.5;
    if ((*locks)(kept)) record.alpha = 0.0;
    if ((*locks)(gone)) {
      record.alpha = 1.0;  // kept took gone's place: its row becomes gone's
      locks->locked[kept.idx()] = 1;
    }
    tracker->apply(record);
    progress->step();
  }
};

/// The quadric placement, but at the locked end of an edge with one (none with two: the
/// edge is not collapsed), so that a kept vertex never moves; the quadric cost is then
/// that of this placement.
template <class Placement>
class LockedPlacement {
 public:
  LockedPlacement(const Placement& placement, const Locks& locks)
      : placement_(placement), locks_(locks) {}

  template <class Profile>
  boost::optional<typename Profile::Point> operator()(const Profile& profile) const {
    const bool l0 = locks_(profile.v0()), l1 = locks_(profile.v1());
    if (l0 && l1) return boost::none;
    if (l0) return profile.p0();
    if (l1) return profile.p1();
    return placement_(profile);
  }

 private:
  Placement placement_;
  const Locks& locks_;
};

/// CGAL's bounded normal change, then legality rule 5 (LegalityOptions::
/// check_input_surface): every triangle around the would-be merged vertex, at the
/// placement, must face the input surface with a cosine above the threshold.
class SurfaceFilter {
 public:
  SurfaceFilter(const InputSurface& surface, double min_cosine)
      : surface_(surface), min_cosine_(min_cosine) {}

  template <class Profile>
  boost::optional<typename Profile::Point> operator()(
      const Profile& profile, boost::optional<typename Profile::Point> placement) const {
    placement = SMS::Bounded_normal_change_filter<>()(profile, placement);
    if (!placement) return placement;
    const Eigen::Vector3d p = to_eigen(*placement);
    // The profile lists the faces at the edge first (they disappear), then the others,
    // each in its face's orientation with the placed vertex second.
    const auto& triangles = profile.triangles();
    auto it = triangles.begin();
    if (profile.left_face_exists()) ++it;
    if (profile.right_face_exists()) ++it;
    for (; it != triangles.end(); ++it) {
      const Eigen::Vector3d a = to_eigen(get(profile.vertex_point_map(), it->v0));
      const Eigen::Vector3d c = to_eigen(get(profile.vertex_point_map(), it->v2));
      // Negated so that a NaN (degenerate triangle) refuses too.
      if (!(surface_.facing(a, p, c) > min_cosine_)) return boost::none;
    }
    return placement;
  }

 private:
  const InputSurface& surface_;
  double min_cosine_;
};

/// CGAL collapses the edges of zero length first, without asking for a placement:
/// ParameterError when one joins two kept vertices (the two would become one).
void refuse_coincident_kept(const SurfaceMesh& sm, const Locks& locks) {
  for (auto e : sm.edges()) {
    const VertexIndex a = sm.vertex(e, 0), b = sm.vertex(e, 1);
    if (locks(a) && locks(b) && sm.point(a) == sm.point(b))
      throw ParameterError("keep: vertices " + std::to_string(a.idx()) + " and " +
                           std::to_string(b.idx()) +
                           " share an edge and a position, and the qem method collapses such "
                           "an edge first; keep one of them");
  }
}

}  // namespace

void simplify_qem(const Mesh& input, Index target, const SimplifyOptions& options,
                  ProgressReporter& reporter, SimplifyResult& result) {
  const auto t0 = std::chrono::steady_clock::now();
  SurfaceMesh sm;
  std::vector<VertexIndex> vs;
  vs.reserve(static_cast<size_t>(input.num_vertices()));
  for (Index v = 0; v < input.num_vertices(); ++v)
    vs.push_back(sm.add_vertex({input.V(v, 0), input.V(v, 1), input.V(v, 2)}));
  for (Index f = 0; f < input.num_faces(); ++f)
    sm.add_face(vs[input.F(f, 0)], vs[input.F(f, 1)], vs[input.F(f, 2)]);

  Locks locks;
  if (!options.keep.empty()) {
    locks.locked.assign(static_cast<size_t>(input.num_vertices()), 0);
    for (Index v : options.keep) locks.locked[static_cast<size_t>(v)] = 1;
    refuse_coincident_kept(sm, locks);
  }
  ProjectionTracker tracker(input.num_vertices());
  ProgressEvery progress(reporter, input.num_vertices());
  TrackingVisitor visitor;
  visitor.sm = &sm;
  visitor.tracker = &tracker;
  visitor.progress = &progress;
  visitor.locks = &locks;
  SMS::GarlandHeckbert_plane_policies<SurfaceMesh, Kernel> gh(sm);
  const auto stop = [&](const auto&, const auto&, std::size_t, std::size_t) {
    return static_cast<Index>(sm.number_of_vertices()) <= target;
  };
  const LockedPlacement placement(gh.get_placement(), locks);
  const auto params =
      CGAL::parameters::get_cost(gh.get_cost()).get_placement(placement).visitor(visitor);
  if (options.legality.check_input_surface) {
    const InputSurface surface(input);
    SMS::edge_collapse(
        sm, stop, params.filter(SurfaceFilter(surface, options.legality.min_surface_cosine)));
  } else {
    SMS::edge_collapse(sm, stop, params.filter(SMS::Bounded_normal_change_filter<>()));
  }

  // Compact in index order (removed vertices and faces are only marked).
  std::vector<Index> old_to_new(static_cast<size_t>(input.num_vertices()), -1);
  result.mesh.V.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  Index n = 0;
  for (VertexIndex v : sm.vertices()) {
    old_to_new[v.idx()] = n;
    result.mesh.V.row(n++) = to_eigen(sm.point(v)).transpose();
  }
  result.mesh.F.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  Index i = 0;
  for (auto f : sm.faces()) {
    int c = 0;
    for (VertexIndex v : sm.vertices_around_face(sm.halfedge(f)))
      result.mesh.F(i, c++) = old_to_new[v.idx()];
    ++i;
  }
  result.P = tracker.matrix(old_to_new);
  result.seconds_simplify =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace specsimp::detail
