// SPDX-License-Identifier: GPL-3.0-or-later
/// @file stl.cpp
/// STL, binary (chosen when the size is exactly 84 + 50 per triangle) or ASCII. Facets
/// store their corners' positions, so corners at the same position are merged into one
/// vertex (in order of first appearance; exact equality, -0 equals 0) and facets with two
/// corners at one position are dropped. Binary STL stores floats; ASCII coordinates are
/// kept exactly as written. An ASCII file may start with a UTF-8 byte order mark.
#include "formats.h"
#include "text.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>

namespace specsimp::io_detail {

namespace {

constexpr std::size_t kBinaryHeader = 84;  ///< 80-byte comment + triangle count
constexpr std::size_t kBinaryFacet = 50;   ///< normal, 3 corners (floats) + 2 attribute bytes

std::uint32_t read_u32_le(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

float read_f32_le(const unsigned char* p) {
  const std::uint32_t u = read_u32_le(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

/// Corner positions of binary STL facets (three per facet).
std::vector<Eigen::Vector3d> binary_corners(const std::string& path, std::string_view text,
                                            std::size_t facets) {
  const unsigned char* data = reinterpret_cast<const unsigned char*>(text.data());
  std::vector<Eigen::Vector3d> corners(3 * facets);
  for (std::size_t t = 0; t < facets; ++t)
    for (int c = 0; c < 3; ++c) {
      const unsigned char* p = data + kBinaryHeader + kBinaryFacet * t + 12 + 12 * c;
      Eigen::Vector3d& q = corners[3 * t + c];
      for (int k = 0; k < 3; ++k) q[k] = read_f32_le(p + 4 * k);
      if (!q.allFinite())
        fail(path, "vertex " + std::to_string(3 * t + c) + " (triangle " + std::to_string(t) +
                       ") has a non-finite coordinate");
    }
  return corners;
}

/// Corner positions of ASCII STL facets ("facet ... outer loop vertex x y z ... endloop").
std::vector<Eigen::Vector3d> ascii_corners(const std::string& path, std::string_view text) {
  std::vector<Eigen::Vector3d> corners;
  TokenCursor tc(text, 0, 1);
  std::string_view tok;
  std::size_t facets = 0, in_loop = 0;
  bool loop_open = false;
  while (tc.next(&tok)) {
    const std::string key = to_lower(tok.substr(0, 16));
    if (key == "facet") {
      ++facets;
    } else if (key == "outer") {
      loop_open = true;
      in_loop = 0;
    } else if (key == "vertex") {
      const std::size_t vi = corners.size();
      Eigen::Vector3d q;
      for (int k = 0; k < 3; ++k) {
        if (!tc.next(&tok)) fail(path, "file ends inside vertex " + std::to_string(vi));
        q[k] = parse_coordinate(path, tc.line_number(), vi, tok);
      }
      corners.push_back(q);
      ++in_loop;
    } else if (key == "endloop") {
      if (!loop_open || in_loop != 3)
        fail_at(path, tc.line_number(),
                "facet " + std::to_string(facets - (facets > 0)) + " has " +
                    std::to_string(in_loop) + " vertices (STL facets are triangles)");
      loop_open = false;
    }
  }
  if (facets == 0) fail(path, "no faces");
  if (corners.size() != 3 * facets || loop_open)
    fail(path, "malformed ASCII STL (" + std::to_string(facets) + " facets but " +
                   std::to_string(corners.size()) + " vertices)");
  return corners;
}

/// Merges corners at equal positions and drops degenerate facets.
PolygonSoup merge_corners(const std::vector<Eigen::Vector3d>& positions) {
  const std::size_t n = positions.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto less = [&](std::size_t a, std::size_t b) {
    const Eigen::Vector3d &p = positions[a], &q = positions[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    return p.z() < q.z();
  };
  std::stable_sort(order.begin(), order.end(), less);
  // group[i]: the first corner (in file order) at corner i's position.
  std::vector<std::size_t> group(n);
  for (std::size_t s = 0; s < n;) {
    std::size_t e = s + 1;
    while (e < n && !less(order[s], order[e])) ++e;
    for (std::size_t j = s; j < e; ++j) group[order[j]] = order[s];
    s = e;
  }
  PolygonSoup soup;
  soup.file_faces = n / 3;
  std::vector<int> vertex_of(n, -1);  // indexed by a group's first corner
  for (std::size_t i = 0; i < n; ++i)
    if (vertex_of[group[i]] < 0) {
      vertex_of[group[i]] = static_cast<int>(soup.points.size());
      soup.points.push_back(positions[i]);
    }
  for (std::size_t t = 0; t < n / 3; ++t) {
    const int a = vertex_of[group[3 * t]], b = vertex_of[group[3 * t + 1]],
              c = vertex_of[group[3 * t + 2]];
    if (a == b || b == c || a == c) continue;
    const int corners[3] = {a, b, c};
    soup.add_face(corners, corners + 3);
    soup.file_face.push_back(t);
  }
  return soup;
}

}  // namespace

PolygonSoup read_stl(const std::string& path, std::string_view text, bool /*attributes*/) {
  const unsigned char* data = reinterpret_cast<const unsigned char*>(text.data());
  if (text.size() >= kBinaryHeader) {
    const std::uint64_t n = read_u32_le(data + 80);
    if (kBinaryHeader + kBinaryFacet * n == text.size()) {
      if (n == 0) fail(path, "no faces");
      return merge_corners(binary_corners(path, text, static_cast<std::size_t>(n)));
    }
  }
  const std::string_view ascii = without_bom(text);
  std::size_t first = 0;
  while (first < ascii.size() && is_space(ascii[first])) ++first;
  if (to_lower(ascii.substr(first, 5)) != "solid") {
    if (text.size() >= kBinaryHeader)
      fail(path, "binary STL header claims " + std::to_string(read_u32_le(data + 80)) +
                     " triangles but the file is " + std::to_string(text.size()) +
                     " bytes (expected 84 + 50 per triangle)");
    fail(path, "not an STL file");
  }
  return merge_corners(ascii_corners(path, ascii));
}

}  // namespace specsimp::io_detail
