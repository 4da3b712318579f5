// SPDX-License-Identifier: GPL-3.0-or-later
// How a mesh of several components shares its vertex budget (component_budget.h).
#include "component_budget.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace specsimp::detail {

std::vector<Index> component_targets(const std::vector<double>& area,
                                     const std::vector<Index>& alive, Index total) {
  const size_t n = area.size();
  std::vector<double> weight(n), lo(n), hi(n);
  double lo_sum = 0, hi_sum = 0, weight_sum = 0;
  for (size_t c = 0; c < n; ++c) {
    weight[c] = std::isfinite(area[c]) && area[c] > 0 ? area[c] : 0.0;
    weight_sum += weight[c];
    lo[c] = static_cast<double>(std::min(kMinComponentVertices, alive[c]));
    hi[c] = static_cast<double>(alive[c]);
    lo_sum += lo[c];
    hi_sum += hi[c];
  }
  if (!(weight_sum > 0) || !std::isfinite(weight_sum))
    for (size_t c = 0; c < n; ++c) weight[c] = static_cast<double>(alive[c]);
  auto share = [&](double scale, size_t c) { return std::clamp(scale * weight[c], lo[c], hi[c]); };
  std::vector<double> x = total <= lo_sum ? lo : hi;
  if (total > lo_sum && total < hi_sum) {
    // Bisection on the scale: sum_c clamp(scale w_c, lo_c, hi_c) = total.
    double a = 0, b = 1;
    auto sum = [&](double scale) {
      double t = 0;
      for (size_t c = 0; c < n; ++c) t += share(scale, c);
      return t;
    };
    // Bounded: components of zero weight stay at their minimum, so the sum may never
    // reach the total (the remainder below places the rest).
    constexpr double kMaxScale = 1e300;
    while (sum(b) < total && b < kMaxScale) b *= 2;
    for (int i = 0; i < 200 && a < b; ++i) {
      const double m = 0.5 * (a + b);
      (sum(m) < total ? a : b) = m;
    }
    for (size_t c = 0; c < n; ++c) x[c] = share(b, c);
  }
  std::vector<Index> t(n);
  Index given = 0;
  for (size_t c = 0; c < n; ++c) given += t[c] = static_cast<Index>(std::floor(x[c]));
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return x[a] - std::floor(x[a]) > x[b] - std::floor(x[b]);
  });
  for (size_t i = 0; given < total && i < n; ++i)
    if (t[order[i]] < alive[order[i]]) {
      ++t[order[i]];
      ++given;
    }
  for (size_t c = 0; given < total && c < n; ++c) {
    const Index more = std::min(alive[c] - t[c], total - given);
    t[c] += more;
    given += more;
  }
  return t;
}

int keep_area_shares(EditMesh& mesh, const std::vector<Index>& labels,
                     const std::vector<double>& area_in) {
  const size_t n = area_in.size();
  if (n < 2) return 0;
  std::vector<double> area(n, 0.0);
  std::vector<Eigen::Vector3d> centroid(n, Eigen::Vector3d::Zero());
  for (Index f = 0; f < mesh.face_capacity(); ++f) {
    if (!mesh.face_alive(f)) continue;
    const auto& t = mesh.face(f);
    const Eigen::Vector3d &a = mesh.position(t[0]), &b = mesh.position(t[1]),
                          &c = mesh.position(t[2]);
    const double A = 0.5 * (b - a).cross(c - a).norm();
    const size_t l = static_cast<size_t>(labels[t[0]]);
    area[l] += A;
    centroid[l] += A * (a + b + c) / 3.0;
  }
  size_t ref = 0;
  for (size_t c = 1; c < n; ++c)
    if (area_in[c] > area_in[ref]) ref = c;
  if (!(area[ref] > 0) || !(area_in[ref] > 0)) return 0;
  const double ref_ratio = area[ref] / area_in[ref];
  std::vector<char> has_locked(n, 0);
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)
    if (mesh.vertex_alive(v) && mesh.locked(v)) has_locked[static_cast<size_t>(labels[v])] = 1;
  std::vector<double> scale(n, 1.0);
  int moved = 0;
  for (size_t c = 0; c < n; ++c) {
    if (c == ref || has_locked[c] || !(area[c] > 0) || !(area_in[c] > 0)) continue;
    const double s = std::sqrt(ref_ratio * area_in[c] / area[c]);
    if (!std::isfinite(s)) continue;
    scale[c] = std::clamp(s, 1.0 / kMaxAreaScale, kMaxAreaScale);
    centroid[c] /= area[c];
    moved += scale[c] != 1.0;
  }
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    if (!mesh.vertex_alive(v)) continue;
    const size_t c = static_cast<size_t>(labels[v]);
    if (scale[c] != 1.0)
      mesh.set_position(v, centroid[c] + scale[c] * (mesh.position(v) - centroid[c]));
  }
  return moved;
}

}  // namespace specsimp::detail
