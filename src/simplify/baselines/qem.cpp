// SPDX-License-Identifier: GPL-3.0-or-later
// QEM baseline: CGAL's Garland-Heckbert plane-quadric edge collapse, with the
// projection P tracked through its collapses.
#include "baselines.h"

#include <specsimp/input_surface.h>
#include <specsimp/edit_mesh.h>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Edge_collapse_visitor_base.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_filter.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <algorithm>
#include <chrono>

namespace specsimp::detail {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using VertexIndex = SurfaceMesh::Vertex_index;
namespace SMS = CGAL::Surface_mesh_simplification;

Eigen::Vector3d to_eigen(const Kernel::Point_3& p) { return {p.x(), p.y(), p.z()}; }

/// Records every collapse in the projection tracker. The merged vertex is placed at the
/// quadric optimum, in general off the edge; its P row takes the weights of the point
/// of the edge closest to it (u' = (1 - alpha) u + alpha v, alpha clamped to [0, 1]).
struct TrackingVisitor : SMS::Edge_collapse_visitor_base<SurfaceMesh> {
  SurfaceMesh* sm = nullptr;
  ProjectionTracker* tracker = nullptr;
  ProgressEvery* progress = nullptr;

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
    tracker->apply(record);
    progress->step();
  }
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

  ProjectionTracker tracker(input.num_vertices());
  ProgressEvery progress(reporter, input.num_vertices());
  TrackingVisitor visitor;
  visitor.sm = &sm;
  visitor.tracker = &tracker;
  visitor.progress = &progress;
  SMS::GarlandHeckbert_plane_policies<SurfaceMesh, Kernel> gh(sm);
  const auto stop = [&](const auto&, const auto&, std::size_t, std::size_t) {
    return static_cast<Index>(sm.number_of_vertices()) <= target;
  };
  const auto params = CGAL::parameters::get_cost(gh.get_cost())
                          .get_placement(gh.get_placement())
                          .visitor(visitor);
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
