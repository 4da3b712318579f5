// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to simplify: per-vertex plane quadrics (Garland-Heckbert), the geometric
// term of the fast engine's key (SimplifyOptions::geometric_weight). Each vertex holds
// the area-weighted squared distance to the planes of the input faces around it and,
// on open meshes, to the planes through its boundary edges perpendicular to their
// face; a collapse u <- v adds v's quadric to u's, so u's quadric measures how far a
// position is from every input face the merged vertex stands for.
#include <specsimp/mesh.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <vector>

namespace specsimp::detail {

/// A symmetric 4 x 4 quadric on homogeneous points (x, y, z, 1), upper triangle.
struct Quadric {
  // xx xy xz xw yy yz yw zz zw ww
  std::array<double, 10> q{};

  /// weight * (n . p + d)^2 as a quadric.
  static Quadric plane(const Eigen::Vector3d& n, double d, double weight);
  Quadric& operator+=(const Quadric& o) {
    for (int i = 0; i < 10; ++i) q[i] += o.q[i];
    return *this;
  }
  /// The quadric's value at p.
  double at(const Eigen::Vector3d& p) const {
    const double x = p.x(), y = p.y(), z = p.z();
    return q[0] * x * x + 2 * q[1] * x * y + 2 * q[2] * x * z + 2 * q[3] * x + q[4] * y * y +
           2 * q[5] * y * z + 2 * q[6] * y + q[7] * z * z + 2 * q[8] * z + q[9];
  }
};

/// Quadrics of every vertex of a mesh, merged as its vertices are.
class QuadricField {
 public:
  QuadricField() = default;
  /// The input's face planes (weight: face area) and boundary planes (weight: squared
  /// edge length times kBoundaryWeight). key_term() multiplies errors by
  /// weight / A^2.5, A the input's area: a quadric is an area times a squared length,
  /// L_evd an inverse length, so the key's two terms scale alike and the mesh's size
  /// does not change the ranking.
  QuadricField(const Mesh& input, double weight);

  bool empty() const { return q_.empty(); }
  /// key_term()'s weight from now on (the constructor's until then).
  void set_weight(double weight) { scale_ = area_ > 0.0 ? weight / std::pow(area_, 2.5) : 0.0; }
  /// Collapse u <- v: u stands for v's faces too.
  void merge(Index u, Index v) { q_[u] += q_[v]; }
  /// The error of placing the merged vertex of u and v at p.
  double error(Index u, Index v, const Eigen::Vector3d& p) const {
    Quadric s = q_[u];
    s += q_[v];
    return s.at(p);
  }
  /// The position minimising the merged quadric of u and v, when it is well defined
  /// (the 3 x 3 system is far from singular) and within half the edge's length of its
  /// midpoint (`pu`, `pv` the ends); false otherwise.
  bool optimum(Index u, Index v, const Eigen::Vector3d& pu, const Eigen::Vector3d& pv,
               Eigen::Vector3d& p) const;
  /// The geometric term of a candidate's key: error(u, v, p) x weight / A^2.5.
  double key_term(Index u, Index v, const Eigen::Vector3d& p) const {
    return scale_ * error(u, v, p);
  }

  /// Boundary planes weigh this much more than a face of the same squared size: an
  /// open mesh keeps its outline (holes, the rim of a scan).
  static constexpr double kBoundaryWeight = 1.0;

 private:
  std::vector<Quadric> q_;
  double area_ = 0.0;
  double scale_ = 0.0;
};

}  // namespace specsimp::detail
