// SPDX-License-Identifier: GPL-3.0-or-later
/// @file ply.cpp
/// PLY 1.0, ASCII and binary (little and big endian), any layout: every scalar type for
/// the coordinates, list counts and indices; any further scalar or list properties on any
/// element, in any order; elements in any order. The coordinates are x, y, z of the first
/// `vertex` element; the faces are the `vertex_indices` (or `vertex_index`) list of the
/// first `face` element. With attributes, the vertex element's other scalar properties are
/// read too (vertex_attributes()); everything else is validated and skipped.
#include "formats.h"
#include "text.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace specsimp::io_detail {

namespace {

bool ply_type_from_name(std::string_view name, ScalarType* type) {
  static const std::pair<const char*, ScalarType> kTypes[] = {
      {"char", ScalarType::Int8},      {"int8", ScalarType::Int8},
      {"uchar", ScalarType::UInt8},    {"uint8", ScalarType::UInt8},
      {"short", ScalarType::Int16},    {"int16", ScalarType::Int16},
      {"ushort", ScalarType::UInt16},  {"uint16", ScalarType::UInt16},
      {"int", ScalarType::Int32},      {"int32", ScalarType::Int32},
      {"uint", ScalarType::UInt32},    {"uint32", ScalarType::UInt32},
      {"float", ScalarType::Float32},  {"float32", ScalarType::Float32},
      {"double", ScalarType::Float64}, {"float64", ScalarType::Float64}};
  for (const auto& [n, t] : kTypes)
    if (name == n) {
      *type = t;
      return true;
    }
  return false;
}

std::size_t ply_type_size(ScalarType t) {
  switch (t) {
    case ScalarType::Int8:
    case ScalarType::UInt8:
      return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16:
      return 2;
    case ScalarType::Int32:
    case ScalarType::UInt32:
    case ScalarType::Float32:
      return 4;
    case ScalarType::Float64:
      return 8;
  }
  return 1;
}

bool is_integral(ScalarType t) { return t != ScalarType::Float32 && t != ScalarType::Float64; }

struct PlyProperty {
  std::string name;
  ScalarType type = ScalarType::Float32;  ///< scalar type, or list entry type
  bool is_list = false;
  ScalarType count_type = ScalarType::UInt8;  ///< list length type
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
  std::size_t line = 0;
};

enum class PlyEncoding { ascii, binary_le, binary_be };

/// What the reader needs from the header.
struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::ascii;
  std::vector<PlyElement> elements;
  std::size_t body = 0;       ///< byte offset of the data
  std::size_t body_line = 0;  ///< line number of the header's last line
  std::size_t vertex_element = 0;
  int xyz[3] = {-1, -1, -1};  ///< property index of x, y, z
  std::size_t face_element = 0;
  int face_list = -1;  ///< property index of vertex_indices
};

PlyProperty parse_property(const std::string& path, std::size_t ln,
                           const std::vector<std::string_view>& tokens) {
  PlyProperty p;
  if (tokens.size() == 5 && tokens[1] == "list") {
    p.is_list = true;
    if (!ply_type_from_name(tokens[2], &p.count_type) || !is_integral(p.count_type))
      fail_at(path, ln, "PLY list length type " + quoted(tokens[2]) + " is not an integer type");
    if (!ply_type_from_name(tokens[3], &p.type))
      fail_at(path, ln, "unknown PLY property type " + quoted(tokens[3]));
    p.name = std::string(tokens[4]);
  } else if (tokens.size() == 3) {
    if (!ply_type_from_name(tokens[1], &p.type))
      fail_at(path, ln, "unknown PLY property type " + quoted(tokens[1]));
    p.name = std::string(tokens[2]);
  } else {
    fail_at(path, ln, "malformed PLY property line");
  }
  return p;
}

/// Parses and checks the header: the elements, their properties, where x, y, z and the
/// face indices are, and that the declared counts can fit in the file.
PlyHeader parse_header(const std::string& path, std::string_view text) {
  PlyHeader h;
  LineCursor cursor(text);
  std::string_view line;
  std::vector<std::string_view> tokens;
  if (!cursor.next(&line)) fail(path, "file contains no data");
  split(line, tokens);
  if (tokens.size() != 1 || tokens[0] != "ply") fail(path, "not a PLY file (missing 'ply' magic)");
  bool have_format = false, ended = false;
  while (cursor.next(&line)) {
    const std::size_t ln = cursor.line_number();
    split(line, tokens);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      if (tokens.size() != 1) fail_at(path, ln, "malformed end_header line");
      ended = true;
      break;
    }
    if (key == "format") {
      if (tokens.size() != 3) fail_at(path, ln, "malformed PLY format line");
      if (tokens[1] == "ascii")
        h.encoding = PlyEncoding::ascii;
      else if (tokens[1] == "binary_little_endian")
        h.encoding = PlyEncoding::binary_le;
      else if (tokens[1] == "binary_big_endian")
        h.encoding = PlyEncoding::binary_be;
      else
        fail_at(path, ln, "unknown PLY format " + quoted(tokens[1]));
      if (tokens[2] != "1.0") fail_at(path, ln, "unsupported PLY version " + quoted(tokens[2]));
      have_format = true;
    } else if (key == "element") {
      PlyElement e;
      if (tokens.size() != 3 || !parse_integer(tokens[2], &e.count) || e.count < 0)
        fail_at(path, ln, "malformed PLY element line");
      e.name = std::string(tokens[1]);
      e.line = ln;
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) fail_at(path, ln, "PLY property before any element");
      h.elements.back().properties.push_back(parse_property(path, ln, tokens));
    } else {
      fail_at(path, ln, "unknown PLY header keyword " + quoted(key));
    }
  }
  if (!ended) fail(path, "PLY header has no end_header line");
  if (!have_format) fail(path, "PLY header has no format line");
  h.body = cursor.offset();
  h.body_line = cursor.line_number();

  const std::size_t none = h.elements.size();
  h.vertex_element = h.face_element = none;
  for (std::size_t e = 0; e < h.elements.size(); ++e) {
    const PlyElement& el = h.elements[e];
    if (el.name == "vertex" && h.vertex_element == none) {
      h.vertex_element = e;
      for (std::size_t p = 0; p < el.properties.size(); ++p)
        for (int k = 0; k < 3; ++k)
          if (el.properties[p].name == std::string(1, static_cast<char>('x' + k)) && h.xyz[k] < 0) {
            if (el.properties[p].is_list) fail_at(path, el.line, "PLY vertex coordinate is a list");
            h.xyz[k] = static_cast<int>(p);
          }
    } else if (el.name == "face" && h.face_element == none) {
      h.face_element = e;
      for (std::size_t p = 0; p < el.properties.size(); ++p) {
        const PlyProperty& prop = el.properties[p];
        if (prop.is_list && (prop.name == "vertex_indices" || prop.name == "vertex_index") &&
            h.face_list < 0)
          h.face_list = static_cast<int>(p);
      }
    }
  }
  if (h.vertex_element == none || h.xyz[0] < 0 || h.xyz[1] < 0 || h.xyz[2] < 0)
    fail(path, "PLY header declares no vertex element with x, y and z");
  if (h.face_element == none || h.elements[h.face_element].count == 0) fail(path, "no faces");
  if (h.face_list < 0) fail(path, "PLY face element has no vertex_indices list");
  if (!is_integral(h.elements[h.face_element].properties[h.face_list].type))
    fail(path, "PLY face vertex indices are not integers");

  // Header claims against the file size, before anything is allocated.
  const bool binary = h.encoding != PlyEncoding::ascii;
  const std::size_t body_size = text.size() - std::min(h.body, text.size());
  long double needed = 0;
  for (const PlyElement& el : h.elements) {
    if (el.properties.empty() && el.count > 0)
      fail_at(path, el.line, "PLY element '" + el.name + "' has no properties");
    long double per_item = 0;
    for (const PlyProperty& p : el.properties)
      per_item += binary
                      ? static_cast<long double>(ply_type_size(p.is_list ? p.count_type : p.type))
                      : 2.0L;
    const std::string what = el.name == "vertex" ? "vertices"
                             : el.name == "face" ? "faces"
                                                 : "'" + el.name + "' elements";
    check_claim(path, static_cast<long double>(el.count), per_item, needed, body_size, text.size(),
                what);
    needed += el.count * per_item;
  }
  return h;
}

/// Values of the ASCII body, token by token.
class AsciiValues {
 public:
  AsciiValues(const std::string& path, std::string_view text, const PlyHeader& h)
      : path_(path), cursor_(text, h.body, h.body_line) {}

  /// The next value, of any type, as a double; false if it is not a finite number.
  bool number(double* value) {
    next();
    return parse_double(token_, value) == NumberStatus::ok;
  }
  /// The next value of an integer type.
  bool integer(long long* value) {
    next();
    return parse_integer(token_, value);
  }
  /// The next value of an attribute; false if it is not finite, thrown if not a number.
  bool attribute(double* value) {
    next();
    const NumberStatus status = parse_double(token_, value);
    if (status == NumberStatus::malformed)
      fail_at(path_, cursor_.line_number(), "malformed number " + quoted(token_));
    return status == NumberStatus::ok;
  }
  /// Skips `n` values, checking they are numbers.
  void skip(ScalarType, std::size_t n) {
    double dummy;
    for (std::size_t i = 0; i < n; ++i) {
      next();
      if (parse_double(token_, &dummy) == NumberStatus::malformed)
        fail_at(path_, cursor_.line_number(), "malformed number " + quoted(token_));
    }
  }
  /// The largest list length the rest of the file could hold.
  std::size_t max_list(ScalarType) const { return std::numeric_limits<std::size_t>::max(); }
  void at_element(const std::string* name, long long index, long long count) {
    name_ = name, index_ = index, count_ = count;
  }
  /// Throws "<path>: line N: <what>" at the current value.
  [[noreturn]] void error(const std::string& what) const {
    fail_at(path_, cursor_.line_number(), what);
  }
  /// Line of the current value, for check_distinct_corners.
  std::size_t line() const { return cursor_.line_number(); }
  std::string shown() const { return quoted(token_); }

 private:
  void next() {
    if (!cursor_.next(&token_))
      fail(path_, "file ends in '" + *name_ + "' " + std::to_string(index_) +
                      " (the header claims " + std::to_string(count_) + ")");
  }

  const std::string& path_;
  TokenCursor cursor_;
  std::string_view token_;
  const std::string* name_ = nullptr;
  long long index_ = 0, count_ = 0;
};

/// Values of a binary body.
class BinaryValues {
 public:
  BinaryValues(const std::string& path, std::string_view text, const PlyHeader& h)
      : path_(path),
        data_(reinterpret_cast<const unsigned char*>(text.data())),
        size_(text.size()),
        pos_(std::min(h.body, text.size())),
        big_endian_(h.encoding == PlyEncoding::binary_be) {}

  void set_type(ScalarType t) { type_ = t; }
  bool number(double* value) {
    *value = read(type_);
    return std::isfinite(*value);
  }
  bool integer(long long* value) {
    const double v = read(type_);
    *value = static_cast<long long>(v);
    return true;
  }
  bool attribute(double* value) { return number(value); }
  void skip(ScalarType t, std::size_t n) {
    const std::size_t bytes = n * ply_type_size(t);
    need(bytes);
    pos_ += bytes;
  }
  std::size_t max_list(ScalarType t) const { return (size_ - pos_) / ply_type_size(t); }
  void at_element(const std::string* name, long long index, long long count) {
    name_ = name, index_ = index, count_ = count;
  }
  [[noreturn]] void error(const std::string& what) const { fail(path_, what); }
  /// No lines in binary data (0: check_distinct_corners names none).
  std::size_t line() const { return 0; }
  std::string shown() const { return "value"; }

 private:
  void need(std::size_t bytes) const {
    if (bytes > size_ - pos_)
      fail(path_, "file ends in '" + *name_ + "' " + std::to_string(index_) +
                      " (the header claims " + std::to_string(count_) + ")");
  }

  /// Reads one value of type `t` as a double.
  double read(ScalarType t) {
    const std::size_t n = ply_type_size(t);
    need(n);
    std::uint64_t u = 0;  // the value's bits, assembled little-endian
    for (std::size_t i = 0; i < n; ++i)
      u |= static_cast<std::uint64_t>(data_[pos_ + (big_endian_ ? n - 1 - i : i)]) << (8 * i);
    pos_ += n;
    switch (t) {
      case ScalarType::Int8:
        return static_cast<std::int8_t>(u);
      case ScalarType::UInt8:
        return static_cast<std::uint8_t>(u);
      case ScalarType::Int16:
        return static_cast<std::int16_t>(u);
      case ScalarType::UInt16:
        return static_cast<std::uint16_t>(u);
      case ScalarType::Int32:
        return static_cast<std::int32_t>(u);
      case ScalarType::UInt32:
        return static_cast<std::uint32_t>(u);
      case ScalarType::Float32: {
        const std::uint32_t u32 = static_cast<std::uint32_t>(u);
        float f;
        std::memcpy(&f, &u32, 4);
        return f;
      }
      case ScalarType::Float64: {
        double d;
        std::memcpy(&d, &u, 8);
        return d;
      }
    }
    return 0.0;
  }

  const std::string& path_;
  const unsigned char* data_;
  std::size_t size_, pos_;
  bool big_endian_;
  ScalarType type_ = ScalarType::UInt8;
  const std::string* name_ = nullptr;
  long long index_ = 0, count_ = 0;
};

/// Typed access for both encodings: ASCII values carry no type.
inline void set_type(AsciiValues&, ScalarType) {}
inline void set_type(BinaryValues& v, ScalarType t) { v.set_type(t); }

/// The vertex element's scalar properties other than x, y and z, as read.
struct VertexColumns {
  std::vector<int> slot;  ///< vertex property -> column, -1 when it is not read
  std::vector<std::vector<double>> values;
  std::vector<long long> non_finite;  ///< per column: the first vertex with such a value, -1
};

template <class Values>
void read_body(const std::string& path, const PlyHeader& h, Values& values, PolygonSoup& soup,
               VertexColumns* columns) {
  const long long nv = h.elements[h.vertex_element].count;
  std::vector<long long> corners;
  for (std::size_t e = 0; e < h.elements.size(); ++e) {
    const PlyElement& el = h.elements[e];
    const bool is_vertex = e == h.vertex_element, is_face = e == h.face_element;
    for (long long i = 0; i < el.count; ++i) {
      values.at_element(&el.name, i, el.count);
      Eigen::Vector3d point = Eigen::Vector3d::Zero();
      for (std::size_t p = 0; p < el.properties.size(); ++p) {
        const PlyProperty& prop = el.properties[p];
        int axis = -1;
        if (is_vertex)
          for (int k = 0; k < 3; ++k)
            if (h.xyz[k] == static_cast<int>(p)) axis = k;
        if (!prop.is_list) {
          if (axis < 0 && is_vertex && columns && columns->slot[p] >= 0) {
            const auto c = static_cast<std::size_t>(columns->slot[p]);
            double v = 0;
            set_type(values, prop.type);
            if (!values.attribute(&v) && columns->non_finite[c] < 0) columns->non_finite[c] = i;
            columns->values[c].push_back(v);
            continue;
          }
          if (axis < 0) {
            values.skip(prop.type, 1);
            continue;
          }
          set_type(values, prop.type);
          if (!values.number(&point[axis]))
            values.error("vertex " + std::to_string(i) +
                         " has a non-finite or malformed coordinate " + values.shown());
          continue;
        }
        long long length = 0;
        set_type(values, prop.count_type);
        if (!values.integer(&length) || length < 0)
          values.error("'" + el.name + "' " + std::to_string(i) + " has a malformed list length " +
                       values.shown());
        if (static_cast<std::size_t>(length) > values.max_list(prop.type))
          values.error("file ends in '" + el.name + "' " + std::to_string(i) +
                       " (its list claims " + std::to_string(length) + " entries)");
        if (!(is_face && static_cast<int>(p) == h.face_list)) {
          values.skip(prop.type, static_cast<std::size_t>(length));
          continue;
        }
        if (length < 3)
          values.error("face " + std::to_string(i) + " has " + std::to_string(length) +
                       " vertices (at least 3 needed)");
        corners.clear();
        set_type(values, prop.type);
        for (long long c = 0; c < length; ++c) {
          long long index = 0;
          if (!values.integer(&index))
            values.error("face " + std::to_string(i) + " has a malformed vertex index " +
                         values.shown());
          if (index < 0 || index >= nv)
            values.error("face " + std::to_string(i) + " refers to vertex " +
                         std::to_string(index) + " but the file has only " + std::to_string(nv) +
                         " vertices");
          corners.push_back(index);
        }
        check_distinct_corners(path, values.line(), static_cast<std::size_t>(i), corners);
        soup.add_face(corners.begin(), corners.end());
      }
      if (is_vertex) soup.points.push_back(point);
    }
  }
}

/// The columns to read: every scalar vertex property but x, y, z and a repeated name (a
/// note in `dropped` for those); list properties are not read.
VertexColumns vertex_columns(const PlyHeader& h, std::vector<std::string>& dropped) {
  const PlyElement& el = h.elements[h.vertex_element];
  VertexColumns columns;
  columns.slot.assign(el.properties.size(), -1);
  for (std::size_t p = 0; p < el.properties.size(); ++p) {
    const PlyProperty& prop = el.properties[p];
    if (static_cast<int>(p) == h.xyz[0] || static_cast<int>(p) == h.xyz[1] ||
        static_cast<int>(p) == h.xyz[2])
      continue;
    bool repeated = false;
    for (std::size_t q = 0; q < p; ++q) repeated |= el.properties[q].name == prop.name;
    if (prop.is_list) continue;
    if (repeated) {
      dropped.push_back("vertex property '" + prop.name + "': a repeated name, not carried");
      continue;
    }
    columns.slot[p] = static_cast<int>(columns.values.size());
    columns.values.emplace_back();
    columns.non_finite.push_back(-1);
  }
  return columns;
}

/// The read columns as attributes, in the file's order: red, green, blue (and alpha) of
/// one type as a Color; nx, ny, nz of one type as a Normal; u, v (or s, t, or texture_u,
/// texture_v) of one type as a TexCoord (unless a property carries that name); every other
/// column a Scalar. A column with a non-finite value is dropped with a note.
MeshAttributes vertex_attributes(const PlyHeader& h, VertexColumns& columns) {
  const PlyElement& el = h.elements[h.vertex_element];
  MeshAttributes out;
  std::vector<int> column_property(columns.values.size());
  for (std::size_t p = 0; p < columns.slot.size(); ++p)
    if (columns.slot[p] >= 0)
      column_property[static_cast<std::size_t>(columns.slot[p])] = static_cast<int>(p);
  std::vector<char> used(columns.values.size(), 0);
  auto find = [&](const std::string& name) -> int {
    for (std::size_t c = 0; c < columns.values.size(); ++c)
      if (!used[c] && el.properties[column_property[c]].name == name) return static_cast<int>(c);
    return -1;
  };
  for (std::size_t c = 0; c < columns.values.size(); ++c)
    if (columns.non_finite[c] >= 0) {
      used[c] = 1;
      out.dropped.push_back("vertex property '" + el.properties[column_property[c]].name +
                            "': vertex " + std::to_string(columns.non_finite[c]) +
                            " has a non-finite value, not carried");
    }
  struct Grouped {
    std::size_t first;  // the position of its first column, for the file order
    VertexAttribute attribute;
  };
  std::vector<Grouped> found;
  auto add = [&](const std::string& name, AttributeKind kind, const std::vector<int>& cs) {
    VertexAttribute a;
    a.name = name;
    a.kind = kind;
    a.type = el.properties[column_property[cs[0]]].type;
    a.values.resize(static_cast<Eigen::Index>(columns.values[cs[0]].size()),
                    static_cast<Eigen::Index>(cs.size()));
    for (std::size_t k = 0; k < cs.size(); ++k) {
      const std::vector<double>& v = columns.values[cs[k]];
      for (std::size_t i = 0; i < v.size(); ++i)
        a.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) =
            to_storage(a.type, v[i]);
      a.columns.push_back(el.properties[column_property[cs[k]]].name);
      used[cs[k]] = 1;
    }
    found.push_back({static_cast<std::size_t>(*std::min_element(cs.begin(), cs.end())), a});
  };
  struct Group {
    const char* name;
    AttributeKind kind;
    std::vector<std::vector<std::string>> spellings;
    const char* optional;  ///< a last column taken when present, or nullptr
  };
  const Group groups[] = {{"color", AttributeKind::Color, {{"red", "green", "blue"}}, "alpha"},
                          {"normal", AttributeKind::Normal, {{"nx", "ny", "nz"}}, nullptr},
                          {"texcoord",
                           AttributeKind::TexCoord,
                           {{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}},
                           nullptr}};
  for (const Group& g : groups) {
    if (find(g.name) >= 0) continue;  // a property of that name: its columns stay Scalars
    for (const std::vector<std::string>& names : g.spellings) {
      std::vector<int> cs;
      for (const std::string& n : names) cs.push_back(find(n));
      if (std::find(cs.begin(), cs.end(), -1) != cs.end()) continue;
      if (g.optional && find(g.optional) >= 0) cs.push_back(find(g.optional));
      const ScalarType type = el.properties[column_property[cs[0]]].type;
      bool same_type = true;
      for (int c : cs) same_type &= el.properties[column_property[c]].type == type;
      if (!same_type) continue;
      add(g.name, g.kind, cs);
      break;
    }
  }
  for (std::size_t c = 0; c < columns.values.size(); ++c)
    if (!used[c])
      add(el.properties[column_property[c]].name, AttributeKind::Scalar, {static_cast<int>(c)});
  std::stable_sort(found.begin(), found.end(),
                   [](const Grouped& a, const Grouped& b) { return a.first < b.first; });
  for (Grouped& g : found) out.vertex.push_back(std::move(g.attribute));
  return out;
}

}  // namespace

PolygonSoup read_ply(const std::string& path, std::string_view text, bool attributes) {
  const PlyHeader h = parse_header(path, text);
  const long long nv = h.elements[h.vertex_element].count;
  const long long nf = h.elements[h.face_element].count;
  if (nv > std::numeric_limits<Index>::max() || nf > std::numeric_limits<Index>::max())
    fail(path, "too many vertices or faces");
  const bool binary = h.encoding != PlyEncoding::ascii;
  const std::size_t body_size = text.size() - std::min(h.body, text.size());
  PolygonSoup soup;
  soup.points.reserve(bounded(nv, binary ? 3 : 6, body_size));
  soup.face_start.reserve(bounded(nf, binary ? 4 : 8, body_size) + 1);
  soup.corners.reserve(3 * bounded(nf, binary ? 4 : 8, body_size));
  std::vector<std::string> dropped;
  VertexColumns columns;
  if (attributes) {
    columns = vertex_columns(h, dropped);
    for (std::vector<double>& c : columns.values) c.reserve(soup.points.capacity());
  }
  VertexColumns* read_columns = attributes ? &columns : nullptr;
  if (binary) {
    BinaryValues values(path, text, h);
    read_body(path, h, values, soup, read_columns);
  } else {
    AsciiValues values(path, text, h);
    read_body(path, h, values, soup, read_columns);
  }
  soup.file_faces = soup.num_faces();
  if (attributes) {
    soup.attributes = vertex_attributes(h, columns);
    dropped.insert(dropped.end(), soup.attributes.dropped.begin(), soup.attributes.dropped.end());
    soup.attributes.dropped = std::move(dropped);
  }
  return soup;
}

}  // namespace specsimp::io_detail
