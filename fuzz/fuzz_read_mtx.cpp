// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: read_matrix_market (fuzz/README.md).
#include <specsimp/io.h>

#include <cmath>

#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using specsimp::fuzz::require;
  const std::string path = specsimp::fuzz::write_temp(data, size, "mtx");
  try {
    const Eigen::SparseMatrix<double> A = specsimp::read_matrix_market(path);
    require(A.rows() >= 0 && A.cols() >= 0, "dimensions are non-negative");
    for (int j = 0; j < A.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it)
        require(std::isfinite(it.value()), "entries are finite");
  } catch (const specsimp::InputError&) {
  }
  return 0;
}
