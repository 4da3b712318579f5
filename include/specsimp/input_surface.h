// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file input_surface.h
/// The surface a simplification started from, as a query structure: closest points
/// (CGAL's AABB tree over its triangles) and the surface normal there (area-weighted
/// vertex normals, interpolated with the barycentric weights of the closest point).
/// Legality rule 5 (EditMesh::surface_ok, the qem baseline's filter) and the
/// closest-point projection (projection.h) are built on it.
///
/// Immutable after construction; every query is const and safe to run from several
/// threads at once.

#include <specsimp/mesh.h>

#include <Eigen/Core>
#include <array>
#include <memory>

namespace specsimp {

/// Closest point of a query on the surface, as a sparse barycentric row: up to three
/// distinct vertices with weights in (0, 1] summing to 1 (one vertex, weight 1, on a
/// degenerate face).
struct SurfacePoint {
  Index face = -1;
  std::array<Index, 3> vertex{{0, 0, 0}};
  std::array<double, 3> weight{{0.0, 0.0, 0.0}};
  int count = 0;
};

class InputSurface {
 public:
  /// Builds the tree over the faces of `mesh` (indices must be valid; not checked
  /// here). A mesh without faces gives an empty surface, which constrains nothing.
  explicit InputSurface(const Mesh& mesh);
  ~InputSurface();
  InputSurface(const InputSurface&) = delete;
  InputSurface& operator=(const InputSurface&) = delete;

  bool empty() const;

  /// Closest point of q on the surface (q finite, surface not empty). `near_face`, a
  /// face of the surface likely close to q (or -1), only speeds the search up: its own
  /// closest point bounds the distance from the start. The result is the same up to
  /// ties between equally close faces.
  SurfacePoint closest(const Eigen::Vector3d& q, Index near_face = -1) const;

  /// The surface normal at the closest point of q: the area-weighted vertex normals
  /// (sums of the incident faces' cross products) interpolated with its weights.
  /// Not normalised; zero where they cancel.
  Eigen::Vector3d normal_near(const Eigen::Vector3d& q, Index near_face = -1) const;

  /// Cosine between the normal of triangle (a, b, c) (right-hand rule) and
  /// normal_near() of its centroid: the measure of bench/check_output, where a face is
  /// folded against the input when it is negative. NaN for a degenerate triangle or a
  /// zero surface normal; 1 on an empty surface.
  double facing(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                const Eigen::Vector3d& c, Index near_face = -1) const;

 private:
  struct Impl;
  std::unique_ptr<const Impl> impl_;
};

}  // namespace specsimp
