// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file formats.h
/// Private to the io module: the per-format readers and what they share. Each reader
/// parses the whole file once into a PolygonSoup, validating as it goes (counts against
/// the file size before anything is allocated, index ranges, finite coordinates), and
/// throws InputError "<path>: [line N: ]<what>" at the first problem.
#include <specsimp/attributes.h>
#include <specsimp/io.h>
#include <specsimp/mesh.h>

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace specsimp::io_detail {

/// The polygons of a file, as read: exact coordinates in file order and each face's
/// corners (0-based, at least three, distinct, in range).
struct PolygonSoup {
  std::vector<Eigen::Vector3d> points;
  std::vector<int> corners;
  /// Face f has corners[face_start[f] .. face_start[f + 1]).
  std::vector<std::size_t> face_start{0};
  /// Faces in the file (STL: facets, degenerate ones included).
  std::size_t file_faces = 0;
  /// Face f is file face file_face[f]; empty when every file face is a face here.
  std::vector<std::size_t> file_face;
  /// Per-vertex attributes, a row per point (read when asked for: OBJ and PLY).
  MeshAttributes attributes;

  std::size_t num_faces() const { return face_start.size() - 1; }
  /// Appends a face whose corners the reader has checked.
  template <class It>
  void add_face(It begin, It end) {
    for (It it = begin; it != end; ++it) corners.push_back(static_cast<int>(*it));
    face_start.push_back(corners.size());
  }
};

/// `attributes`: also read the per-vertex attributes into PolygonSoup::attributes (OBJ:
/// vt and vn when they are one per vertex; PLY: the vertex element's scalar properties).
PolygonSoup read_obj(const std::string& path, std::string_view text, bool attributes);
PolygonSoup read_off(const std::string& path, std::string_view text, bool attributes);
PolygonSoup read_ply(const std::string& path, std::string_view text, bool attributes);
PolygonSoup read_stl(const std::string& path, std::string_view text, bool attributes);

/// Fan-triangulates the soup's polygons and drops vertices no face uses.
Mesh mesh_from_soup(const std::string& path, const PolygonSoup& soup, ReadInfo* info);

/// Throws "header claims <count> <what> but the file is only N bytes" when `count`
/// records of at least `min_bytes` each (after `already` bytes of earlier records) cannot
/// fit in the `available` bytes after the header: absurd counts are caught before
/// anything is allocated. Text records get the loosest bound (2 bytes: one character and
/// a separator), so a merely truncated file is reported where it goes wrong instead.
void check_claim(const std::string& path, long double count, long double min_bytes,
                 long double already, std::size_t available, std::size_t file_size,
                 const std::string& what);

/// A capacity hint for `count` records of at least `min_bytes` in `available` bytes.
std::size_t bounded(long long count, std::size_t min_bytes, std::size_t available);

/// Parses coordinate `token` of vertex `vertex`; throws (with the line) unless finite.
double parse_coordinate(const std::string& path, std::size_t line, std::size_t vertex,
                        std::string_view token);

/// Throws unless the corners of face `face` are distinct (line 0: no line to name).
void check_distinct_corners(const std::string& path, std::size_t line, std::size_t face,
                            const std::vector<long long>& corners);

}  // namespace specsimp::io_detail
