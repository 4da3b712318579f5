// SPDX-License-Identifier: GPL-3.0-or-later
// ProjectionTracker (edit_mesh.h): P = Q_n ... Q_1 through the collapses (Eq. 4.5).
#include <specsimp/edit_mesh.h>
#include <specsimp/errors.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace specsimp {

ProjectionTracker::ProjectionTracker(Index num_fine_vertices)
    : rows_(static_cast<size_t>(num_fine_vertices)) {
  for (Index v = 0; v < num_fine_vertices; ++v) rows_[v] = {{v, 1.0}};
}

void ProjectionTracker::apply(const CollapseRecord& r) {
  // Eq. 4.3 / 4.4: row u' = (1 - alpha) row_u + alpha row_v; merge two sorted rows.
  const auto& a = rows_[r.u];
  const auto& b = rows_[r.v];
  std::vector<std::pair<Index, double>> merged;
  merged.reserve(a.size() + b.size());
  size_t i = 0, j = 0;
  const double wa = 1.0 - r.alpha, wb = r.alpha;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i].first < b[j].first)) {
      merged.emplace_back(a[i].first, wa * a[i].second);
      ++i;
    } else if (i == a.size() || b[j].first < a[i].first) {
      merged.emplace_back(b[j].first, wb * b[j].second);
      ++j;
    } else {
      merged.emplace_back(a[i].first, wa * a[i].second + wb * b[j].second);
      ++i;
      ++j;
    }
  }
  // Drop exact zeros (alpha = 0 or 1).
  merged.erase(std::remove_if(merged.begin(), merged.end(),
                              [](const auto& e) { return e.second == 0.0; }),
               merged.end());
  rows_[r.u].swap(merged);
  std::vector<std::pair<Index, double>>().swap(rows_[r.v]);
}

Eigen::SparseMatrix<double> ProjectionTracker::matrix(const std::vector<Index>& old_to_new) const {
  SPECSIMP_ASSERT(old_to_new.size() == rows_.size(), "vertex map size mismatch");
  Index n_coarse = 0;
  size_t nnz = 0;
  for (size_t v = 0; v < old_to_new.size(); ++v)
    if (old_to_new[v] >= 0) {
      n_coarse = std::max(n_coarse, old_to_new[v] + 1);
      nnz += rows_[v].size();
    }
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(nnz);
  for (size_t v = 0; v < old_to_new.size(); ++v)
    if (old_to_new[v] >= 0)
      for (const auto& [col, w] : rows_[v]) t.emplace_back(old_to_new[v], col, w);
  Eigen::SparseMatrix<double> P(n_coarse, static_cast<Index>(rows_.size()));
  P.setFromTriplets(t.begin(), t.end());
  return P;
}

}  // namespace specsimp
