// SPDX-License-Identifier: GPL-3.0-or-later
/// @file read_mesh.cpp
/// read_mesh: the format by extension, the file read once by its reader (obj.cpp,
/// off.cpp, ply.cpp, stl.cpp) into a polygon soup, then fan-triangulated.
#include "file.h"
#include "formats.h"
#include "text.h"

#include <specsimp/errors.h>
#include <specsimp/io.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace specsimp {

namespace io_detail {

void check_claim(const std::string& path, long double count, long double min_bytes,
                 long double already, std::size_t available, std::size_t file_size,
                 const std::string& what) {
  if (already + count * min_bytes > static_cast<long double>(available) + 1.0L) {
    std::ostringstream os;
    os << "header claims " << static_cast<unsigned long long>(count) << " " << what
       << " but the file is only " << file_size << " bytes";
    fail(path, os.str());
  }
}

std::size_t bounded(long long count, std::size_t min_bytes, std::size_t available) {
  return static_cast<std::size_t>(
      std::min<long long>(count, static_cast<long long>(available / min_bytes + 1)));
}

double parse_coordinate(const std::string& path, std::size_t line, std::size_t vertex,
                        std::string_view token) {
  double v = 0.0;
  switch (parse_double(token, &v)) {
    case NumberStatus::ok:
      return v;
    case NumberStatus::non_finite:
      fail_at(path, line,
              "vertex " + std::to_string(vertex) + " has a non-finite coordinate " + quoted(token));
    case NumberStatus::malformed:
      break;
  }
  fail_at(path, line,
          "vertex " + std::to_string(vertex) + " has a malformed coordinate " + quoted(token));
}

void check_distinct_corners(const std::string& path, std::size_t line, std::size_t face,
                            const std::vector<long long>& corners) {
  // A short face compares its pairs; a long polygon sorts a copy, so that the check stays
  // linear-log in the number of corners.
  constexpr std::size_t kPairwiseUpTo = 16;
  long long repeated = 0;
  bool found = false;
  if (corners.size() <= kPairwiseUpTo) {
    for (std::size_t i = 1; i < corners.size() && !found; ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (corners[i] == corners[j]) {
          repeated = corners[i];
          found = true;
          break;
        }
  } else {
    // The message names the corner whose earlier twin comes first in the list, as the
    // pairwise scan does: the repeat with the smallest second position.
    std::vector<std::pair<long long, std::size_t>> sorted(corners.size());
    for (std::size_t i = 0; i < corners.size(); ++i) sorted[i] = {corners[i], i};
    std::sort(sorted.begin(), sorted.end());
    std::size_t first_repeat = corners.size();
    for (std::size_t i = 1; i < sorted.size(); ++i)
      if (sorted[i].first == sorted[i - 1].first && sorted[i].second < first_repeat)
        first_repeat = sorted[i].second;
    if (first_repeat < corners.size()) {
      repeated = corners[first_repeat];
      found = true;
    }
  }
  if (!found) return;
  const std::string what =
      "face " + std::to_string(face) + " uses vertex " + std::to_string(repeated) + " twice";
  if (line) fail_at(path, line, what);
  fail(path, what);
}

Mesh mesh_from_soup(const std::string& path, const PolygonSoup& soup, ReadInfo* info) {
  const std::size_t nv = soup.points.size();
  const std::size_t face_count = soup.num_faces();
  if (face_count == 0) {
    if (soup.file_faces > 0)
      fail(path, "no faces (all " + std::to_string(soup.file_faces) + " facets are degenerate)");
    fail(path, "no faces");
  }
  std::vector<char> used(nv, 0);
  std::size_t triangles = 0;
  Index polygons = 0;
  for (std::size_t f = 0; f < face_count; ++f) {
    const std::size_t k = soup.face_start[f + 1] - soup.face_start[f];
    triangles += k - 2;
    if (k > 3) ++polygons;
  }
  for (int c : soup.corners) used[static_cast<std::size_t>(c)] = 1;
  if (nv > static_cast<std::size_t>(std::numeric_limits<Index>::max()) ||
      triangles > static_cast<std::size_t>(std::numeric_limits<Index>::max()))
    fail(path, "too many vertices or triangles");

  std::vector<Index> file_to_mesh(nv, -1);
  Index kept = 0;
  for (std::size_t i = 0; i < nv; ++i)
    if (used[i]) file_to_mesh[i] = kept++;

  Mesh mesh;
  mesh.V.resize(kept, 3);
  for (std::size_t i = 0; i < nv; ++i)
    if (file_to_mesh[i] >= 0) mesh.V.row(file_to_mesh[i]) = soup.points[i].transpose();
  mesh.F.resize(static_cast<Eigen::Index>(triangles), 3);
  std::vector<Index> face_to_file;
  if (info) face_to_file.resize(triangles);
  Eigen::Index row = 0;
  for (std::size_t f = 0; f < face_count; ++f) {
    const std::size_t first = soup.face_start[f], end = soup.face_start[f + 1];
    const Index a = file_to_mesh[static_cast<std::size_t>(soup.corners[first])];
    const Index file_face = static_cast<Index>(soup.file_face.empty() ? f : soup.file_face[f]);
    for (std::size_t c = first + 1; c + 1 < end; ++c) {
      if (info) face_to_file[static_cast<std::size_t>(row)] = file_face;
      mesh.F(row, 0) = a;
      mesh.F(row, 1) = file_to_mesh[static_cast<std::size_t>(soup.corners[c])];
      mesh.F(row, 2) = file_to_mesh[static_cast<std::size_t>(soup.corners[c + 1])];
      ++row;
    }
  }

  if (info) {
    info->file_vertices = static_cast<Index>(nv);
    info->file_faces = static_cast<Index>(soup.file_faces);
    info->triangulated_polygons = polygons;
    info->dropped_unreferenced = static_cast<Index>(nv) - kept;
    info->file_to_mesh = std::move(file_to_mesh);
    info->face_to_file = std::move(face_to_file);
  }
  return mesh;
}

}  // namespace io_detail

namespace {

/// The file's polygons (and, with `attributes`, its per-vertex attributes).
io_detail::PolygonSoup read_soup(const std::string& path, bool attributes) {
  using namespace io_detail;
  const std::string ext = extension_of(path);
  const std::string e = to_lower(ext);
  PolygonSoup (*reader)(const std::string&, std::string_view, bool) = nullptr;
  if (e == ".obj")
    reader = read_obj;
  else if (e == ".off")
    reader = read_off;
  else if (e == ".ply")
    reader = read_ply;
  else if (e == ".stl")
    reader = read_stl;
  else
    fail(path, "unknown mesh format '" + ext + "' (expected .obj, .off, .ply or .stl)");

  const std::string bytes = read_file_bytes(path);
  if (bytes.empty()) fail(path, "file is empty");
  // A binary STL's 80-byte header may start with any bytes: read_stl looks for a BOM itself.
  const std::string_view text = e == ".stl" ? std::string_view(bytes) : without_bom(bytes);
  if ((e == ".obj" || e == ".off") && is_blank(text)) fail(path, "file contains no data");
  return reader(path, text, attributes);
}

}  // namespace

Mesh read_mesh(const std::string& path, ReadInfo* info) {
  return io_detail::mesh_from_soup(path, read_soup(path, false), info);
}

Mesh read_mesh_with_attributes(const std::string& path, MeshAttributes* attributes,
                               ReadInfo* info) {
  const io_detail::PolygonSoup soup = read_soup(path, true);
  ReadInfo own;
  ReadInfo& read_info = info ? *info : own;
  Mesh mesh = io_detail::mesh_from_soup(path, soup, &read_info);
  if (attributes) {
    std::vector<Index> mesh_to_file(static_cast<std::size_t>(mesh.num_vertices()));
    for (std::size_t i = 0; i < read_info.file_to_mesh.size(); ++i)
      if (read_info.file_to_mesh[i] >= 0)
        mesh_to_file[read_info.file_to_mesh[i]] = static_cast<Index>(i);
    *attributes = renumber_attributes(soup.attributes, mesh_to_file);
  }
  return mesh;
}

}  // namespace specsimp
