// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the io tests share (io_test, io_errors_test, matrix_market_test): a fixture with
// a fresh temporary directory, byte builders for binary formats, exact comparisons.
#include <specsimp/errors.h>
#include <specsimp/io.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "temp_dir.h"
#include "test_meshes.h"

namespace specsimp::iotest {

namespace fs = std::filesystem;
using test::data_path;

/// A fresh temporary directory per test, removed afterwards.
class IoTest : public test::TempDirTest {
 protected:
  /// Names of the files in the temporary directory.
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      names.push_back(e.path().filename().string());
    return names;
  }
};

/// True if every coordinate has the same bits (so -0.0 != 0.0 and denormals count).
inline bool bit_identical(const MatrixX3d& a, const MatrixX3d& b) {
  if (a.rows() != b.rows()) return false;
  return std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

inline bool same_faces(const MatrixX3i& a, const MatrixX3i& b) {
  return a.rows() == b.rows() && (a.rows() == 0 || a == b);
}

/// A mesh whose coordinates need all 17 digits, plus awkward values.
inline Mesh awkward_mesh() {
  Mesh m = test::icosphere(2, 1.0 / 3.0);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    for (int k = 0; k < 3; ++k) m.V(i, k) = m.V(i, k) * std::exp(jitter(rng)) + jitter(rng) / 7.0;
  m.V.row(0) << -0.0, 5e-324, 1e-310;    // negative zero and denormals
  m.V.row(1) << 3.0e38, -2.5e-300, 0.1;  // near float max, tiny
  m.V.row(2) << 1.0 / 3.0, -123456789.123456789, 1e-17;
  return m;
}

inline std::string to_crlf(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\n') out += '\r';
    out += c;
  }
  return out;
}

inline void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
}
inline void put_f32(std::string& s, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  put_u32(s, u);
}
inline void put_f64_be(std::string& s, double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, 8);
  for (int i = 7; i >= 0; --i) s += static_cast<char>((u >> (8 * i)) & 0xff);
}
inline void put_u32_be(std::string& s, std::uint32_t v) {
  for (int i = 3; i >= 0; --i) s += static_cast<char>((v >> (8 * i)) & 0xff);
}

/// Binary STL of the mesh's triangles (positions rounded to float).
/// A binary little-endian PLY of three float vertices (`xyz`, 9 values) and one
/// triangle whose indices are written as 32-bit `index_type` ("int" or "uint").
inline std::string binary_triangle_ply(const std::string& index_type,
                                       const std::array<float, 9>& xyz,
                                       const std::array<std::uint32_t, 3>& indices) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar " +
      index_type + " vertex_indices\nend_header\n";
  for (float c : xyz) put_f32(s, c);
  s += '\3';
  for (std::uint32_t i : indices) put_u32(s, i);
  return s;
}

inline std::string binary_stl(const Mesh& m) {
  std::string s(80, ' ');
  s.replace(0, 5, "solid");  // binary files may start with "solid" too
  put_u32(s, static_cast<std::uint32_t>(m.num_faces()));
  for (Index f = 0; f < m.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) put_f32(s, 0.0f);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) put_f32(s, static_cast<float>(m.V(m.F(f, c), k)));
    s += std::string(2, '\0');
  }
  return s;
}

inline std::string ascii_stl(const Mesh& m) {
  std::ostringstream os;
  os.precision(9);
  os << "solid test object\n";
  for (Index f = 0; f < m.num_faces(); ++f) {
    os << "  facet normal 0 0 0\n    outer loop\n";
    for (int c = 0; c < 3; ++c)
      os << "      vertex " << static_cast<float>(m.V(m.F(f, c), 0)) << " "
         << static_cast<float>(m.V(m.F(f, c), 1)) << " " << static_cast<float>(m.V(m.F(f, c), 2))
         << "\n";
    os << "    endloop\n  endfacet\n";
  }
  os << "endsolid test object\n";
  return os.str();
}

/// Checks that an STL read of `m` gives the same triangles at float precision (binary
/// STL stores floats; ASCII STL's decimals are read exactly, so they round to the floats).
inline void expect_same_triangles_as_float(const Mesh& read, const Mesh& m) {
  ASSERT_EQ(read.num_faces(), m.num_faces());
  EXPECT_EQ(read.num_vertices(), m.num_vertices());  // duplicates merged
  for (Index f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(static_cast<float>(read.V(read.F(f, c), k)),
                  static_cast<float>(m.V(m.F(f, c), k)));
}

/// Expects read_mesh to throw InputError whose message contains `needle`.
inline void expect_read_error(const std::string& p, const std::string& needle) {
  try {
    read_mesh(p);
    ADD_FAILURE() << "no exception for " << p;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << "message: " << what;
    EXPECT_NE(what.find(p), std::string::npos) << "message does not name the file: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type for " << p << ": " << e.what();
  }
}

}  // namespace specsimp::iotest
