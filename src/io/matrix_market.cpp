// SPDX-License-Identifier: GPL-3.0-or-later
/// @file matrix_market.cpp
/// Matrix Market coordinate files (the projection matrices specsimp writes and reads).
///
/// Written: "%%MatrixMarket matrix coordinate real general", 1-based, 17 significant
/// digits, every stored entry (explicit zeros included), column by column.
/// Read: coordinate real or integer, general or symmetric (lower triangle stored, as the
/// format requires); comments and blank lines anywhere after the banner, CRLF line ends.
/// Duplicate entries are summed. Every problem is an InputError "<path>: line N: ...".

#include <specsimp/errors.h>
#include <specsimp/io.h>

#include "file.h"
#include "text.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <string_view>
#include <vector>

namespace specsimp {

namespace {

using io_detail::append_double;
using io_detail::append_int;
using io_detail::fail;
using io_detail::fail_at;
using io_detail::LineCursor;
using io_detail::NumberStatus;
using io_detail::parse_double;
using io_detail::parse_integer;
using io_detail::quoted;
using io_detail::read_file_bytes;
using io_detail::split;
using io_detail::to_lower;

/// Parses a finite double; underflow gives zero.
bool parse_finite(std::string_view token, double* value) {
  return parse_double(token, value) == NumberStatus::ok;
}

}  // namespace

std::string matrix_market_contents(const std::string& path, const Eigen::SparseMatrix<double>& A) {
  std::string out = "%%MatrixMarket matrix coordinate real general\n";
  long long entries = 0;
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) {
      if (!std::isfinite(it.value()))
        throw InputError("cannot write " + path + ": entry (" + std::to_string(it.row() + 1) +
                         ", " + std::to_string(it.col() + 1) + ") is not finite");
      ++entries;
    }
  out.reserve(out.size() + 64 + static_cast<std::size_t>(entries) * 40);
  append_int(out, A.rows());
  out += ' ';
  append_int(out, A.cols());
  out += ' ';
  append_int(out, entries);
  out += '\n';
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) {
      append_int(out, static_cast<long long>(it.row()) + 1);
      out += ' ';
      append_int(out, static_cast<long long>(it.col()) + 1);
      out += ' ';
      append_double(out, it.value());
      out += '\n';
    }
  return out;
}

void write_matrix_market(const std::string& path, const Eigen::SparseMatrix<double>& A) {
  write_file_atomic(path, matrix_market_contents(path, A));
}

namespace {

/// read_matrix_market(); `expected_rows` and `expected_cols` >= 0: the shape the file must
/// declare, checked at the size line, before anything is allocated.
Eigen::SparseMatrix<double> read_matrix_market_shaped(const std::string& path,
                                                      long long expected_rows,
                                                      long long expected_cols) {
  const std::string bytes = read_file_bytes(path);
  if (bytes.empty()) fail(path, "file is empty");
  const std::string_view text = io_detail::without_bom(bytes);

  LineCursor cursor(text);
  // Next line that is neither blank nor a comment.
  std::vector<std::string_view> tokens;
  auto next_data = [&](std::string_view* line) {
    while (cursor.next(line)) {
      split(*line, tokens);
      if (!tokens.empty() && tokens[0].front() != '%') return true;
    }
    return false;
  };

  std::string_view line;
  cursor.next(&line);
  split(line, tokens);
  if (tokens.empty() || to_lower(tokens[0]) != "%%matrixmarket")
    fail_at(path, 1, "not a Matrix Market file (missing %%MatrixMarket banner)");
  if (tokens.size() != 5) fail_at(path, 1, "malformed banner (expected 5 words)");
  if (to_lower(tokens[1]) != "matrix")
    fail_at(path, 1, "unsupported object " + quoted(tokens[1]) + " (expected 'matrix')");
  if (to_lower(tokens[2]) != "coordinate")
    fail_at(path, 1, "unsupported format " + quoted(tokens[2]) + " (expected 'coordinate')");
  const std::string field = to_lower(tokens[3]);
  if (field != "real" && field != "integer")
    fail_at(path, 1, "unsupported field " + quoted(tokens[3]) + " (expected 'real' or 'integer')");
  const std::string symmetry = to_lower(tokens[4]);
  if (symmetry != "general" && symmetry != "symmetric")
    fail_at(path, 1, "unsupported symmetry " + quoted(tokens[4]) +
                         " (expected 'general' or 'symmetric')");
  const bool symmetric = symmetry == "symmetric";

  if (!next_data(&line)) fail(path, "file ends before the size line");
  const std::size_t size_line = cursor.line_number();
  long long rows = -1, cols = -1, nnz = -1;
  if (tokens.size() != 3 || !parse_integer(tokens[0], &rows) || !parse_integer(tokens[1], &cols) ||
      !parse_integer(tokens[2], &nnz))
    fail_at(path, size_line, "malformed size line (expected 'rows cols entries')");
  constexpr long long kMaxDim = std::numeric_limits<int>::max() - 1;
  if (rows < 0 || cols < 0 || nnz < 0 || rows > kMaxDim || cols > kMaxDim)
    fail_at(path, size_line, "matrix size out of range");
  if (symmetric && rows != cols) fail_at(path, size_line, "a symmetric matrix must be square");
  if (expected_rows >= 0 && (rows != expected_rows || cols != expected_cols))
    fail_at(path, size_line,
            "the matrix is " + std::to_string(rows) + " x " + std::to_string(cols) + " but " +
                std::to_string(expected_rows) + " x " + std::to_string(expected_cols) +
                " is needed");
  const long double capacity = symmetric ? static_cast<long double>(rows) * (rows + 1) / 2
                                         : static_cast<long double>(rows) * cols;
  if (static_cast<long double>(nnz) > capacity)
    fail_at(path, size_line, "more entries (" + std::to_string(nnz) + ") than the matrix has cells");
  // An absurd count is reported before anything is allocated; every entry needs at least
  // two bytes, which leaves truncated files to be reported where they end.
  const std::size_t rest = text.size() - cursor.offset();
  if (static_cast<long double>(nnz) * 2 > static_cast<long double>(rest) + 1)
    fail_at(path, size_line, "size line claims " + std::to_string(nnz) +
                                 " entries but the file is only " + std::to_string(text.size()) +
                                 " bytes");

  // Assembling a sparse matrix stores one index per column and, transposed, per row,
  // whatever its entries: a tiny file must not claim 10^9 of either
  // (fuzz/corpus/fuzz_read_mtx/oom-columns.mtx, slow-rows.mtx).
  constexpr long long kFreeDimension = 1LL << 24;
  for (const auto& [n, what] : {std::make_pair(rows, "rows"), std::make_pair(cols, "columns")})
    if (n > kFreeDimension && static_cast<long double>(n) > 16.0L * text.size())
      fail_at(path, size_line, "size line claims " + std::to_string(n) + " " + what +
                                   " but the file is only " + std::to_string(text.size()) + " bytes");

  using Triplet = Eigen::Triplet<double, int>;
  std::vector<Triplet> triplets;
  long long found = 0;
  try {
    const std::size_t hint = static_cast<std::size_t>(std::min<long long>(nnz, rest / 6 + 1));
    triplets.reserve(symmetric ? 2 * hint : hint);
    while (next_data(&line)) {
      if (found == nnz)
        fail_at(path, cursor.line_number(), "more entries than the " + std::to_string(nnz) + " declared");
      long long i = 0, j = 0;
      double v = 0.0;
      if (tokens.size() != 3) fail_at(path, cursor.line_number(), "malformed entry (expected 'row col value')");
      if (!parse_integer(tokens[0], &i) || !parse_integer(tokens[1], &j))
        fail_at(path, cursor.line_number(), "malformed row or column index");
      if (i < 1 || i > rows || j < 1 || j > cols)
        fail_at(path, cursor.line_number(), "entry (" + std::to_string(i) + ", " + std::to_string(j) +
                                   ") is outside the " + std::to_string(rows) + " by " +
                                   std::to_string(cols) + " matrix");
      if (!parse_finite(tokens[2], &v))
        fail_at(path, cursor.line_number(), "malformed or non-finite value " + quoted(tokens[2]));
      if (symmetric && i < j)
        fail_at(path, cursor.line_number(), "entry (" + std::to_string(i) + ", " + std::to_string(j) +
                                   ") is above the diagonal of a symmetric matrix");
      triplets.emplace_back(static_cast<int>(i - 1), static_cast<int>(j - 1), v);
      if (symmetric && i != j)
        triplets.emplace_back(static_cast<int>(j - 1), static_cast<int>(i - 1), v);
      ++found;
    }
    if (found < nnz)
      fail_at(path, cursor.line_number(), "file ends after " + std::to_string(found) + " of " +
                                 std::to_string(nnz) + " entries");
    Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    A.setFromTriplets(triplets.begin(), triplets.end());
    A.makeCompressed();
    return A;
  } catch (const std::bad_alloc&) {
    fail(path, "matrix too large (" + std::to_string(rows) + " by " + std::to_string(cols) + ")");
  }
}

}  // namespace

Eigen::SparseMatrix<double> read_matrix_market(const std::string& path) {
  return read_matrix_market_shaped(path, -1, -1);
}

Eigen::SparseMatrix<double> read_matrix_market(const std::string& path, Index rows, Index cols) {
  return read_matrix_market_shaped(path, rows, cols);
}

}  // namespace specsimp
