// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the library: how far the moves made after a simplification (the spectral
// polish's steps, the own-part moves) may turn or shrink a face of the output.
#include <specsimp/mesh.h>

#include <Eigen/Core>

namespace specsimp::detail {

/// A move is refused when a face turns by this much (cosine of the angle between its
/// normals before and after) or keeps less than this share of its area.
constexpr double kMinFacingCosine = 0.5;
constexpr double kMinAreaShare = 0.25;

/// A face's area and unit normal (zero on a face without area).
struct FaceShape {
  double area = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

/// Face t of F at positions X.
inline FaceShape face_shape(const MatrixX3d& X, const MatrixX3i& F, Index t) {
  const Eigen::Vector3d a = X.row(F(t, 0)).transpose(), b = X.row(F(t, 1)).transpose(),
                        c = X.row(F(t, 2)).transpose();
  const Eigen::Vector3d N = (b - a).cross(c - a);
  const double norm = N.norm();
  FaceShape s;
  s.area = 0.5 * norm;
  if (norm > 0) s.normal = N / norm;
  return s;
}

/// Whether a face that was `before` a move may be `after` it: turned by less than
/// kMinFacingCosine's angle, at least kMinAreaShare of its area kept (never a face that had
/// no area: it has no normal to keep).
inline bool face_holds(const FaceShape& before, const FaceShape& after) {
  return after.area >= kMinAreaShare * before.area &&
         after.normal.dot(before.normal) > kMinFacingCosine;
}

}  // namespace specsimp::detail
