// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of Matrix Market reading and writing (include/specsimp/io.h).
#include "io_test_support.h"

namespace specsimp {
namespace {

using namespace iotest;

// Matrix Market
// ---------------------------------------------------------------------------------------

Eigen::SparseMatrix<double> random_sparse(int rows, int cols, int entries, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (int e = 0; e < entries; ++e)
    t.emplace_back(static_cast<int>(rng() % rows), static_cast<int>(rng() % cols),
                   value(rng) / 3.0 * std::pow(10.0, static_cast<int>(rng() % 40) - 20));
  Eigen::SparseMatrix<double> A(rows, cols);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

/// Exact equality of size, pattern and values.
void expect_same_sparse(const Eigen::SparseMatrix<double>& a,
                        const Eigen::SparseMatrix<double>& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  ASSERT_EQ(a.nonZeros(), b.nonZeros());
  Eigen::SparseMatrix<double> ca = a, cb = b;
  ca.makeCompressed();
  cb.makeCompressed();
  for (Eigen::Index j = 0; j < ca.outerSize(); ++j) {
    Eigen::SparseMatrix<double>::InnerIterator ia(ca, j), ib(cb, j);
    for (; ia && ib; ++ia, ++ib) {
      EXPECT_EQ(ia.row(), ib.row());
      EXPECT_EQ(std::memcmp(&ia.valueRef(), &ib.valueRef(), sizeof(double)), 0)
          << ia.value() << " vs " << ib.value();
    }
    EXPECT_FALSE(ia);
    EXPECT_FALSE(ib);
  }
}

TEST_F(IoTest, MatrixMarketRoundTripIsExact) {
  Eigen::SparseMatrix<double> A = random_sparse(37, 211, 900, 7);
  A.coeffRef(0, 0) = 0.1;
  A.coeffRef(36, 210) = 5e-324;
  A.coeffRef(1, 2) = -0.0;
  A.coeffRef(2, 3) = 0.0;  // an explicit zero stays stored
  write_matrix_market(path("a.mtx"), A);
  expect_same_sparse(read_matrix_market(path("a.mtx")), A);

  std::ifstream in(path("a.mtx"));
  std::string banner;
  std::getline(in, banner);
  EXPECT_EQ(banner, "%%MatrixMarket matrix coordinate real general");

  // Uncompressed input and empty matrices.
  Eigen::SparseMatrix<double> U(5, 3);
  U.insert(4, 2) = 2.5;
  U.insert(0, 0) = 1.0;
  write_matrix_market(path("u.mtx"), U);
  expect_same_sparse(read_matrix_market(path("u.mtx")), U);
  for (auto [r, c] : {std::pair<int, int>{0, 0}, {3, 4}}) {
    Eigen::SparseMatrix<double> E(r, c);
    write_matrix_market(path("e.mtx"), E);
    expect_same_sparse(read_matrix_market(path("e.mtx")), E);
  }
  EXPECT_EQ(files().size(), 3u);
}

TEST_F(IoTest, MatrixMarketSymmetricCommentsCrlfIntegerDuplicates) {
  const std::string sym =
      "%%MatrixMarket matrix coordinate real symmetric\r\n% a comment\r\n%\r\n\r\n3 3 4\r\n"
      "1 1 2.0\r\n2 1 -1\r\n% comment among entries\r\n3 2 +0.5e1\r\n3 3 4\r\n";
  const Eigen::SparseMatrix<double> S = read_matrix_market(write("s.mtx", sym));
  Eigen::MatrixXd expected(3, 3);
  expected << 2, -1, 0, -1, 0, 5, 0, 5, 4;
  EXPECT_EQ(Eigen::MatrixXd(S), expected);

  const std::string integer =
      "%%matrixmarket MATRIX Coordinate integer General\n2 2 3\n1 2 3\n1 2 4\n2 1 -7\n";
  const Eigen::SparseMatrix<double> I = read_matrix_market(write("i.mtx", integer));
  EXPECT_EQ(I.coeff(0, 1), 7.0);  // duplicates are summed
  EXPECT_EQ(I.coeff(1, 0), -7.0);
}

/// Expects read_matrix_market to throw InputError whose message contains `needle`.
void expect_mm_error(const std::string& p, const std::string& needle) {
  try {
    read_matrix_market(p);
    ADD_FAILURE() << "no exception for " << p;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << "message: " << what;
    EXPECT_NE(what.find(p), std::string::npos) << "message does not name the file: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

TEST_F(IoTest, MatrixMarketMalformed) {
  const std::string banner = "%%MatrixMarket matrix coordinate real general\n";
  expect_mm_error(path("missing.mtx"), "No such file");
  expect_mm_error(write("empty.mtx", ""), "empty");
  expect_mm_error(write("nobanner.mtx", "3 3 1\n1 1 1\n"), "line 1");
  expect_mm_error(write("array.mtx", "%%MatrixMarket matrix array real general\n2 2\n1\n2\n3\n4\n"),
                  "array");
  expect_mm_error(
      write("complex.mtx", "%%MatrixMarket matrix coordinate complex general\n1 1 1\n1 1 1 0\n"),
      "complex");
  expect_mm_error(
      write("pattern.mtx", "%%MatrixMarket matrix coordinate pattern general\n1 1 1\n1 1\n"),
      "pattern");
  expect_mm_error(
      write("skew.mtx", "%%MatrixMarket matrix coordinate real skew-symmetric\n2 2 1\n2 1 1\n"),
      "skew");
  expect_mm_error(write("nosize.mtx", banner + "% only a comment\n"), "size line");
  expect_mm_error(write("badsize.mtx", banner + "3 3\n"), "line 2");
  expect_mm_error(write("negsize.mtx", banner + "-3 3 0\n"), "line 2");
  expect_mm_error(write("row0.mtx", banner + "3 3 1\n0 1 1.0\n"), "line 3");
  expect_mm_error(write("rowbig.mtx", banner + "3 3 2\n1 1 1\n4 1 1.0\n"), "line 4");
  expect_mm_error(write("colbig.mtx", banner + "3 3 1\n1 9 1.0\n"), "outside");
  expect_mm_error(write("few.mtx", banner + "3 3 3\n1 1 1\n2 2 2\n"), "2 of 3 entries");
  expect_mm_error(write("many.mtx", banner + "3 3 1\n1 1 1\n2 2 2\n"), "line 4");
  expect_mm_error(write("nan.mtx", banner + "3 3 1\n1 1 nan\n"), "line 3");
  expect_mm_error(write("garbage.mtx", banner + "3 3 1\n1 1 x\n"), "line 3");
  expect_mm_error(write("extra.mtx", banner + "3 3 1\n1 1 1 1\n"), "line 3");
  expect_mm_error(
      write("upper.mtx", "%%MatrixMarket matrix coordinate real symmetric\n3 3 1\n1 2 1\n"),
      "above the diagonal");
  expect_mm_error(
      write("nonsquare.mtx", "%%MatrixMarket matrix coordinate real symmetric\n3 2 0\n"), "square");
  expect_mm_error(write("huge.mtx", banner + "10 10 1000000000\n1 1 1\n"), "1000000000");
  expect_mm_error(write("cells.mtx", banner + "2 2 5\n1 1 1\n1 1 1\n1 1 1\n1 1 1\n1 1 1\n"),
                  "cells");
}

TEST_F(IoTest, MatrixMarketWriteErrors) {
  Eigen::SparseMatrix<double> A(2, 2);
  A.insert(0, 0) = 1.0;
  EXPECT_THROW(write_matrix_market("/nonexistent/dir/a.mtx", A), InputError);
  A.coeffRef(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(write_matrix_market(path("inf.mtx"), A), InputError);
  EXPECT_TRUE(files().empty());
}

// Fuzz finding (fuzz/corpus/fuzz_read_mtx/oom-columns.mtx): an empty matrix claiming
// 2 x 10^9 columns allocated 8 GB of column indices; rows likewise.
TEST_F(IoTest, MatrixMarketClaimingHugeColumnsIsRefused) {
  EXPECT_THROW(read_matrix_market(write("cols.mtx",
                                        "%%MatrixMarket matrix coordinate real general\n"
                                        "2 2000000000 0\n")),
               InputError);
  // fuzz/corpus/fuzz_read_mtx/slow-rows.mtx: 1.7 x 10^8 rows took seconds to assemble.
  EXPECT_THROW(read_matrix_market(write("rows.mtx",
                                        "%%MatrixMarket matrix coordinate integer general\n"
                                        "166666666 2 0\n")),
               InputError);
  const auto A = read_matrix_market(
      write("ok.mtx", "%%MatrixMarket matrix coordinate real general\n2 1000 0\n"));
  EXPECT_EQ(A.cols(), 1000);
}

TEST_F(IoTest, MatrixMarketOfAnotherShapeIsRefusedAtItsSizeLine) {
  // The size line is the file's third line; the entry after it would be refused later.
  const std::string p = write("shape.mtx",
                              "%%MatrixMarket matrix coordinate real general\n% comment\n"
                              "134217728 134217728 1\n9 9 x\n");
  try {
    read_matrix_market(p, 300, 642);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              p + ": line 3: the matrix is 134217728 x 134217728 but 300 x 642 is needed");
  }
  const auto A = read_matrix_market(
      write("right.mtx", "%%MatrixMarket matrix coordinate real general\n2 3 1\n1 3 0.5\n"), 2, 3);
  EXPECT_EQ(A.coeff(0, 2), 0.5);
}

}  // namespace
}  // namespace specsimp
