// SPDX-License-Identifier: GPL-3.0-or-later
/// @file obj.cpp
/// Wavefront OBJ: the `v` and `f` records (v, v/vt, v//vn, v/vt/vn corners; negative
/// indices count back from the last vertex) and, with attributes, the `vt` and `vn`
/// records, carried when every corner of a vertex names the same one; every other record
/// is ignored.
#include "formats.h"
#include "text.h"

#include <algorithm>
#include <array>
#include <limits>

namespace specsimp::io_detail {

namespace {

/// One kind of corner reference (vt or vn) and the records it refers to.
struct CornerRefs {
  CornerRefs(const char* record_name, const char* meaning) : record(record_name), what(meaning) {}

  const char* record;                         ///< "vt" or "vn"
  const char* what;                           ///< "texture coordinates", "normals"
  std::vector<std::array<double, 3>> values;  ///< the records, missing components 0
  int width = 0;                              ///< the most components of a record
  long long non_finite = -1;                  ///< the first record not finite, 0-based
  std::vector<long long> of_corner;           ///< per corner: 0-based record, -1 none
  long long max_ref = -1;
  std::size_t max_ref_line = 0;

  /// Parses a record's values (at least `least`, at most three are read).
  void add_record(const std::string& path, std::size_t ln,
                  const std::vector<std::string_view>& tokens, std::size_t least) {
    const std::size_t n = values.size();
    if (tokens.size() < 1 + least)
      fail_at(path, ln,
              std::string(record) + " " + std::to_string(n + 1) + " has fewer than " +
                  std::to_string(least) + " values");
    std::array<double, 3> v{0, 0, 0};
    const std::size_t count = std::min<std::size_t>(3, tokens.size() - 1);
    for (std::size_t k = 0; k < count; ++k) {
      const NumberStatus status = parse_double(tokens[1 + k], &v[k]);
      if (status == NumberStatus::malformed)
        fail_at(path, ln,
                std::string(record) + " " + std::to_string(n + 1) + " has a malformed value " +
                    quoted(tokens[1 + k]));
      if (status == NumberStatus::non_finite && non_finite < 0)
        non_finite = static_cast<long long>(n);
    }
    width = std::max(width, static_cast<int>(count));
    values.push_back(v);
  }

  /// Records the reference `part` of a corner (empty: none).
  void add_corner(const std::string& path, std::size_t ln, std::size_t face,
                  std::string_view part) {
    long long ref = 0;
    if (part.empty() || !parse_integer(part, &ref)) {
      of_corner.push_back(-1);
      return;
    }
    long long index = ref > 0 ? ref - 1 : static_cast<long long>(values.size()) + ref;
    if (ref == 0 || index < 0)
      fail_at(path, ln,
              "face " + std::to_string(face) + " refers to " + record + " " + std::to_string(ref) +
                  (ref == 0 ? " (OBJ indices start at 1)"
                            : " but only " + std::to_string(values.size()) + " precede it"));
    if (index > max_ref) max_ref = index, max_ref_line = ln;
    of_corner.push_back(index);
  }

  /// The attribute, when each vertex has one record (else a note in `dropped`).
  void to_attribute(const std::string& path, const PolygonSoup& soup, const char* name,
                    AttributeKind kind, MeshAttributes& out) const {
    if (max_ref >= static_cast<long long>(values.size()))
      fail_at(path, max_ref_line,
              std::string("a face refers to ") + record + " " + std::to_string(max_ref + 1) +
                  " but the file has only " + std::to_string(values.size()));
    bool any = false;
    for (long long r : of_corner) any |= r >= 0;
    if (!any) return;
    const std::string prefix = std::string(what) + " (" + record + "): ";
    if (non_finite >= 0) {
      out.dropped.push_back(prefix + record + " " + std::to_string(non_finite + 1) +
                            " is not finite, not carried");
      return;
    }
    std::vector<long long> of_vertex(soup.points.size(), -2);  // -2: no corner yet
    for (std::size_t c = 0; c < soup.corners.size(); ++c) {
      long long& mine = of_vertex[static_cast<std::size_t>(soup.corners[c])];
      if (mine == -2) mine = of_corner[c];
      if (mine == of_corner[c]) continue;
      const std::string v = "v " + std::to_string(soup.corners[c] + 1);
      if (mine < 0 || of_corner[c] < 0)
        out.dropped.push_back(prefix + "only some corners of " + v + " have one, not carried");
      else
        out.dropped.push_back(prefix + "not one per vertex (" + v + " has " + record + " " +
                              std::to_string(mine + 1) + " and " +
                              std::to_string(of_corner[c] + 1) + ": a seam), not carried");
      return;
    }
    for (std::size_t v = 0; v < of_vertex.size(); ++v)
      if (of_vertex[v] == -1) {
        out.dropped.push_back(prefix + "v " + std::to_string(v + 1) + " has none, not carried");
        return;
      }
    VertexAttribute a;
    a.name = name;
    a.kind = kind;
    a.values = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(soup.points.size()), width);
    for (std::size_t v = 0; v < of_vertex.size(); ++v)
      if (of_vertex[v] >= 0)
        for (int k = 0; k < width; ++k)
          a.values(static_cast<Eigen::Index>(v), k) =
              values[static_cast<std::size_t>(of_vertex[v])][k];
    out.vertex.push_back(std::move(a));
  }
};

}  // namespace

PolygonSoup read_obj(const std::string& path, std::string_view text, bool attributes) {
  PolygonSoup soup;
  CornerRefs texcoords("vt", "texture coordinates"), normals("vn", "normals");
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
    } else if (attributes && tokens[0] == "vt") {
      texcoords.add_record(path, ln, tokens, 1);
    } else if (attributes && tokens[0] == "vn") {
      normals.add_record(path, ln, tokens, 3);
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
        std::string_view refs[3];  // v, vt, vn
        while (slash != std::string_view::npos) {
          const std::size_t next = corner.find('/', slash + 1);
          const std::string_view part =
              corner.substr(slash + 1, next == std::string_view::npos ? next : next - slash - 1);
          long long dummy = 0;
          if (++parts > 3 || (!part.empty() && !parse_integer(part, &dummy))) malformed(corner);
          refs[parts - 1] = part;
          slash = next;
        }
        if (attributes) {
          texcoords.add_corner(path, ln, fi, refs[1]);
          normals.add_corner(path, ln, fi, refs[2]);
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
  if (attributes) {
    texcoords.to_attribute(path, soup, "texcoord", AttributeKind::TexCoord, soup.attributes);
    normals.to_attribute(path, soup, "normal", AttributeKind::Normal, soup.attributes);
  }
  return soup;
}

}  // namespace specsimp::io_detail
