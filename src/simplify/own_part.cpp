// SPDX-License-Identifier: GPL-3.0-or-later
// move_to_own_parts() (own_part.h).
#include "own_part.h"

#include "move_limits.h"

#include <specsimp/input_surface.h>

#include <algorithm>
#include <map>
#include <memory>

namespace specsimp::detail {
namespace {

/// The move's search: bisection steps, and how much past the shortest move it goes (so
/// that the vertex is not left on the boundary between the parts).
constexpr int kBisections = 12;
constexpr double kMoveMargin = 1.25;

Eigen::Vector3d position(const Mesh& mesh, const SurfacePoint& p) {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int c = 0; c < p.count; ++c) x += p.weight[c] * mesh.V.row(p.vertex[c]).transpose();
  return x;
}

}  // namespace

Index move_to_own_parts(const Mesh& input, Mesh& output, const Eigen::SparseMatrix<double>& P,
                        const std::vector<Index>& fixed) {
  Index parts = 0;
  const std::vector<Index> label = component_labels(input, &parts);
  if (parts <= 1 || output.num_vertices() == 0 || input.num_faces() == 0) return 0;
  const Index n = output.num_vertices();
  // Each output vertex's part: that of the input vertices it stands for (a collapse
  // never joins two parts, so any of them).
  std::vector<Index> own(static_cast<size_t>(n), -1);
  for (Index j = 0; j < P.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(P, j); it; ++it)
      if (own[static_cast<size_t>(it.row())] < 0) own[static_cast<size_t>(it.row())] = label[j];
  std::vector<bool> is_fixed(static_cast<size_t>(n), false);
  for (Index v : fixed) is_fixed[static_cast<size_t>(v)] = true;
  std::vector<std::vector<Index>> faces_of(static_cast<size_t>(n));
  for (Index t = 0; t < output.num_faces(); ++t)
    for (int c = 0; c < 3; ++c) faces_of[static_cast<size_t>(output.F(t, c))].push_back(t);

  // Each output part's area and area centroid (what the moves change).
  Index out_parts = 0;
  const std::vector<Index> out_label = component_labels(output, &out_parts);
  // `centroid`, when asked for: area-weighted sums, to be divided by the area.
  auto part_areas = [&](std::vector<double>& area, std::vector<Eigen::Vector3d>* centroid) {
    area.assign(static_cast<size_t>(out_parts), 0.0);
    if (centroid) centroid->assign(static_cast<size_t>(out_parts), Eigen::Vector3d::Zero());
    for (Index t = 0; t < output.num_faces(); ++t) {
      const double A = face_shape(output.V, output.F, t).area;
      const size_t l = static_cast<size_t>(out_label[output.F(t, 0)]);
      area[l] += A;
      if (centroid)
        for (int c = 0; c < 3; ++c)
          (*centroid)[l] += A / 3.0 * output.V.row(output.F(t, c)).transpose();
    }
  };
  std::vector<double> area_before;
  part_areas(area_before, nullptr);
  std::vector<char> touched(static_cast<size_t>(out_parts), 0),
      has_fixed(static_cast<size_t>(out_parts), 0);
  for (Index v : fixed) has_fixed[static_cast<size_t>(out_label[v])] = 1;

  const InputSurface whole(input);
  std::map<Index, std::unique_ptr<InputSurface>> part_surface;  // built when first needed
  Index moved = 0;
  auto move_pass = [&] {
    for (Index v = 0; v < n; ++v) {
      const Index mine = own[static_cast<size_t>(v)];
      if (mine < 0 || is_fixed[static_cast<size_t>(v)]) continue;
      const SurfacePoint nearest = whole.closest(output.V.row(v).transpose());
      if (nearest.face < 0 || label[input.F(nearest.face, 0)] == mine) continue;
      std::unique_ptr<InputSurface>& surface = part_surface[mine];
      if (!surface) {
        Mesh part;
        part.V = input.V;  // the tree holds the part's faces only
        std::vector<Index> rows;
        for (Index t = 0; t < input.num_faces(); ++t)
          if (label[input.F(t, 0)] == mine) rows.push_back(t);
        part.F.resize(static_cast<Index>(rows.size()), 3);
        for (size_t r = 0; r < rows.size(); ++r)
          part.F.row(static_cast<Index>(r)) = input.F.row(rows[r]);
        surface = std::make_unique<InputSurface>(part);
      }
      const SurfacePoint on_own = surface->closest(output.V.row(v).transpose());
      if (on_own.face < 0) continue;
      const Eigen::RowVector3d before = output.V.row(v);
      const std::vector<Index>& around = faces_of[static_cast<size_t>(v)];
      std::vector<FaceShape> start;
      for (Index t : around) start.push_back(face_shape(output.V, output.F, t));
      // The shortest move toward that point after which the vertex is nearest its own part
      // (bisection on the segment; the point itself is the last resort): the part's shape
      // and area, which its eigenvalues are made of, change as little as they can.
      const Eigen::Vector3d from = before.transpose(), to = position(input, on_own);
      auto own_nearest = [&](double s) {
        const SurfacePoint p = whole.closest(from + s * (to - from));
        return p.face >= 0 && label[input.F(p.face, 0)] == mine;
      };
      double lo = 0.0, hi = 1.0;  // lo: nearest another part; hi: nearest its own, or 1
      for (int i = 0; i < kBisections; ++i) {
        const double mid = 0.5 * (lo + hi);
        (own_nearest(mid) ? hi : lo) = mid;
      }
      const double past = std::min(1.0, kMoveMargin * hi);
      const double s = own_nearest(past) ? past : own_nearest(hi) ? hi : 1.0;
      output.V.row(v) = (from + s * (to - from)).transpose();
      bool holds = true;
      for (size_t i = 0; i < start.size() && holds; ++i)
        holds = face_holds(start[i], face_shape(output.V, output.F, around[i]));
      if (holds) {
        ++moved;
        touched[static_cast<size_t>(out_label[v])] = 1;
      } else {
        output.V.row(v) = before;
      }
    }
  };
  move_pass();
  // A part the moves shrank or grew takes its area back (scaled about its area centroid,
  // unless it holds a fixed vertex): on a small part a few moved vertices change its
  // area, and so its eigenvalues and its heat kernel, which go as its inverse.
  std::vector<double> area_after;
  std::vector<Eigen::Vector3d> centroid;
  part_areas(area_after, &centroid);
  for (Index v = 0; v < n; ++v) {
    const size_t c = static_cast<size_t>(out_label[v]);
    if (!touched[c] || has_fixed[c] || !(area_after[c] > 0) || !(area_before[c] > 0)) continue;
    const double scale = std::sqrt(area_before[c] / area_after[c]);
    const Eigen::Vector3d o = centroid[c] / area_after[c];
    output.V.row(v) = (o + scale * (output.V.row(v).transpose() - o)).transpose();
  }
  // The grown parts may reach into the other parts again: their vertices move once more.
  move_pass();
  return moved;
}

}  // namespace specsimp::detail
