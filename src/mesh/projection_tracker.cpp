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

namespace {

using Row = std::vector<std::pair<Index, double>>;

/// Eq. 4.3 / 4.4 on one pair of rows: row_u = (1 - alpha) row_u + alpha row_v (two
/// sorted rows merged, exact zeros of alpha = 0 or 1 dropped); row_v is released.
void merge_rows(Row& u, Row& v, double alpha) {
  Row merged;
  merged.reserve(u.size() + v.size());
  size_t i = 0, j = 0;
  const double wa = 1.0 - alpha, wb = alpha;
  while (i < u.size() || j < v.size()) {
    if (j == v.size() || (i < u.size() && u[i].first < v[j].first)) {
      merged.emplace_back(u[i].first, wa * u[i].second);
      ++i;
    } else if (i == u.size() || v[j].first < u[i].first) {
      merged.emplace_back(v[j].first, wb * v[j].second);
      ++j;
    } else {
      merged.emplace_back(u[i].first, wa * u[i].second + wb * v[j].second);
      ++i;
      ++j;
    }
  }
  merged.erase(std::remove_if(merged.begin(), merged.end(),
                              [](const auto& e) { return e.second == 0.0; }),
               merged.end());
  u.swap(merged);
  Row().swap(v);
}

/// The rows of the vertices `old_to_new` keeps as a sparse matrix of `cols` columns,
/// each row's column c moved to column_of(c).
template <class ColumnOf>
Eigen::SparseMatrix<double> assemble(const std::vector<Row>& rows,
                                     const std::vector<Index>& old_to_new, Index cols,
                                     ColumnOf&& column_of) {
  SPECSIMP_ASSERT(old_to_new.size() == rows.size(), "vertex map size mismatch");
  Index n_coarse = 0;
  size_t nnz = 0;
  for (size_t v = 0; v < old_to_new.size(); ++v)
    if (old_to_new[v] >= 0) {
      n_coarse = std::max(n_coarse, old_to_new[v] + 1);
      nnz += rows[v].size();
    }
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(nnz);
  for (size_t v = 0; v < old_to_new.size(); ++v)
    if (old_to_new[v] >= 0)
      for (const auto& [col, w] : rows[v]) t.emplace_back(old_to_new[v], column_of(col), w);
  Eigen::SparseMatrix<double> P(n_coarse, cols);
  P.setFromTriplets(t.begin(), t.end());
  return P;
}

}  // namespace

void ProjectionTracker::apply(const CollapseRecord& r) {
  merge_rows(rows_[r.u], rows_[r.v], r.alpha);
  if (!segment_rows_.empty()) merge_rows(segment_rows_[r.u], segment_rows_[r.v], r.alpha);
}

void ProjectionTracker::start_segment() {
  segment_rows_.assign(rows_.size(), {});
  for (size_t v = 0; v < rows_.size(); ++v)
    if (!rows_[v].empty()) segment_rows_[v] = {{static_cast<Index>(v), 1.0}};
}

Eigen::SparseMatrix<double> ProjectionTracker::matrix(const std::vector<Index>& old_to_new) const {
  return assemble(rows_, old_to_new, static_cast<Index>(rows_.size()), [](Index c) { return c; });
}

Eigen::SparseMatrix<double> ProjectionTracker::segment_matrix(
    const std::vector<Index>& old_to_new, const std::vector<Index>& start_to_new) const {
  SPECSIMP_ASSERT(!segment_rows_.empty(), "segment_matrix() without start_segment()");
  SPECSIMP_ASSERT(start_to_new.size() == rows_.size(), "vertex map size mismatch");
  Index cols = 0;
  for (Index c : start_to_new) cols = std::max(cols, c + 1);
  return assemble(segment_rows_, old_to_new, cols, [&](Index c) {
    SPECSIMP_ASSERT(start_to_new[c] >= 0, "segment row names a vertex dead at its start");
    return start_to_new[c];
  });
}

}  // namespace specsimp
