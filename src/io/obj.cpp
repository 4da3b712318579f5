// SPDX-License-Identifier: GPL-3.0-or-later
/// @file obj.cpp
/// Wavefront OBJ: the `v` and `f` records (v, v/vt, v//vn, v/vt/vn corners; negative
/// indices count back from the last vertex); every other record is ignored.
#include "formats.h"
#include "text.h"

#include <limits>

namespace specsimp::io_detail {

PolygonSoup read_obj(const std::string& path, std::string_view text) {
  PolygonSoup soup;
  LineCursor cursor(text);
  std::string_view line;
  std::vector<std::string_view> tokens;
  std::vector<long long> corners;
  long long max_index = -1;  // largest 0-based positive reference
  std::size_t max_index_line = 0;
  while (cursor.next(&line)) {
    line = strip_comment(line, '#');
    split(line, tokens);
    if (tokens.empty()) continue;
    const std::size_t ln = cursor.line_number();
    if (tokens[0] == "v") {
      const std::size_t vi = soup.points.size();
      if (tokens.size() < 4)
        fail_at(path, ln, "vertex " + std::to_string(vi) + " has fewer than 3 coordinates");
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k) p[k] = parse_coordinate(path, ln, vi, tokens[1 + k]);
      soup.points.push_back(p);
    } else if (tokens[0] == "f") {
      const std::size_t fi = soup.num_faces();
      auto malformed = [&](std::string_view corner) {
        fail_at(
            path, ln,
            "face " + std::to_string(fi) + " has a malformed vertex reference " + quoted(corner));
      };
      if (tokens.size() < 4)
        fail_at(path, ln, "face " + std::to_string(fi) + " has fewer than 3 vertices");
      corners.clear();
      for (std::size_t t = 1; t < tokens.size(); ++t) {
        const std::string_view corner = tokens[t];
        std::size_t slash = corner.find('/');
        long long ref = 0;
        if (!parse_integer(corner.substr(0, slash), &ref)) malformed(corner);
        int parts = 1;
        while (slash != std::string_view::npos) {
          const std::size_t next = corner.find('/', slash + 1);
          const std::string_view part =
              corner.substr(slash + 1, next == std::string_view::npos ? next : next - slash - 1);
          long long dummy = 0;
          if (++parts > 3 || (!part.empty() && !parse_integer(part, &dummy))) malformed(corner);
          slash = next;
        }
        long long index = 0;
        if (ref > 0) {
          index = ref - 1;
          if (index > max_index) {
            max_index = index;
            max_index_line = ln;
          }
        } else if (ref < 0) {
          index = static_cast<long long>(soup.points.size()) + ref;
          if (index < 0)
            fail_at(path, ln,
                    "face " + std::to_string(fi) + " refers to vertex " + std::to_string(ref) +
                        " but only " + std::to_string(soup.points.size()) + " vertices precede it");
        } else {
          fail_at(path, ln,
                  "face " + std::to_string(fi) + " refers to vertex 0 (OBJ indices start at 1)");
        }
        corners.push_back(index);
      }
      check_distinct_corners(path, ln, fi, corners);
      if (max_index > std::numeric_limits<int>::max())
        fail_at(path, ln,
                "face " + std::to_string(fi) + " refers to vertex " +
                    std::to_string(max_index + 1) + " (too large)");
      soup.add_face(corners.begin(), corners.end());
    }
  }
  if (max_index >= static_cast<long long>(soup.points.size()))
    fail_at(path, max_index_line,
            "a face refers to vertex " + std::to_string(max_index + 1) + " but the file has only " +
                std::to_string(soup.points.size()) + " vertices");
  soup.file_faces = soup.num_faces();
  return soup;
}

}  // namespace specsimp::io_detail
