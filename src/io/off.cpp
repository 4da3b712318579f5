// SPDX-License-Identifier: GPL-3.0-or-later
/// @file off.cpp
/// ASCII OFF (with the optional ST/C/N prefixes of the keyword; the per-vertex and
/// per-face colours, normals and texture coordinates after the required fields are
/// ignored). Comments ('#') and blank lines anywhere; the counts may share the keyword's
/// line. 4OFF/nOFF and binary OFF are refused.
#include "formats.h"
#include "text.h"

#include <limits>

namespace specsimp::io_detail {

namespace {

/// Throws unless `keyword` is OFF with optional ST, C and N prefixes (3D only).
void check_keyword(const std::string& path, std::size_t line, std::string_view keyword) {
  std::string_view k = keyword;
  for (std::string_view prefix : {"ST", "C", "N"})
    if (k.substr(0, prefix.size()) == prefix) k.remove_prefix(prefix.size());
  if (!k.empty() && (k.front() == '4' || k.front() == 'n'))
    fail_at(path, line, "OFF variant " + quoted(keyword) + " is not supported (only 3D OFF)");
  if (k != "OFF")
    fail_at(path, line, "not an OFF file (expected 'OFF' header, found " + quoted(keyword) + ")");
}

}  // namespace

PolygonSoup read_off(const std::string& path, std::string_view text, bool /*attributes*/) {
  PolygonSoup soup;
  LineCursor cursor(text);
  std::string_view line;
  std::vector<std::string_view> tokens;

  if (!cursor.next_content(&line, '#')) fail(path, "file contains no data");
  split(line, tokens);
  check_keyword(path, cursor.line_number(), tokens[0]);
  tokens.erase(tokens.begin());
  if (!tokens.empty() && to_lower(tokens[0]) == "binary")
    fail(path, "binary OFF files are not supported");
  if (tokens.empty()) {
    if (!cursor.next_content(&line, '#')) fail(path, "file ends before the vertex and face counts");
    split(line, tokens);
  }
  const std::size_t counts_line = cursor.line_number();
  long long nv = -1, nf = -1, ne = 0;
  if (tokens.size() < 2 || tokens.size() > 3 || !parse_integer(tokens[0], &nv) ||
      !parse_integer(tokens[1], &nf) || (tokens.size() == 3 && !parse_integer(tokens[2], &ne)) ||
      nv < 0 || nf < 0)
    fail_at(path, counts_line, "malformed vertex/face/edge counts");
  const std::size_t rest = text.size() - std::min(text.size(), cursor.offset());
  check_claim(path, static_cast<long double>(nv), 2, 0, rest, text.size(), "vertices");
  check_claim(path, static_cast<long double>(nf), 2, 2.0L * nv, rest, text.size(), "faces");
  if (nv > std::numeric_limits<Index>::max() || nf > std::numeric_limits<Index>::max())
    fail(path, "too many vertices or faces");

  soup.points.reserve(bounded(nv, 6, rest));
  soup.corners.reserve(3 * bounded(nf, 8, rest));
  soup.face_start.reserve(bounded(nf, 8, rest) + 1);
  for (long long i = 0; i < nv; ++i) {
    if (!cursor.next_content(&line, '#'))
      fail(path,
           "file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    const std::size_t ln = cursor.line_number();
    split(line, tokens);
    if (tokens.size() < 3)
      fail_at(path, ln, "vertex " + std::to_string(i) + " has fewer than 3 coordinates");
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k)
      p[k] = parse_coordinate(path, ln, static_cast<std::size_t>(i), tokens[k]);
    soup.points.push_back(p);
  }
  std::vector<long long> corners;
  for (long long f = 0; f < nf; ++f) {
    if (!cursor.next_content(&line, '#'))
      fail(path, "file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    const std::size_t ln = cursor.line_number();
    auto face_error = [&](const std::string& what) {
      fail_at(path, ln, "face " + std::to_string(f) + " " + what);
    };
    split(line, tokens);
    long long k = 0;
    if (!parse_integer(tokens[0], &k)) face_error("has a malformed vertex count");
    if (k < 3) face_error("has " + std::to_string(k) + " vertices (at least 3 needed)");
    if (static_cast<long long>(tokens.size()) - 1 < k)
      face_error("lists fewer than " + std::to_string(k) + " vertex indices");
    corners.clear();
    for (long long c = 1; c <= k; ++c) {
      const std::string_view token = tokens[static_cast<std::size_t>(c)];
      long long index = 0;
      if (!parse_integer(token, &index))
        face_error("has a malformed vertex index " + quoted(token));
      if (index < 0 || index >= nv)
        face_error("refers to vertex " + std::to_string(index) + " but the file has only " +
                   std::to_string(nv) + " vertices");
      corners.push_back(index);
    }
    check_distinct_corners(path, ln, static_cast<std::size_t>(f), corners);
    soup.add_face(corners.begin(), corners.end());
  }
  soup.file_faces = soup.num_faces();
  return soup;
}

}  // namespace specsimp::io_detail
