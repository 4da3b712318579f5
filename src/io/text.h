// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file text.h
/// Private to the io module: the text scanner shared by every reader (OBJ, OFF, PLY,
/// ASCII STL, Matrix Market) and the number formatting shared by every writer.
/// Locale independent throughout (std::from_chars / std::to_chars).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace specsimp::io_detail {

/// Throws InputError "<path>: <what>".
[[noreturn]] void fail(const std::string& path, const std::string& what);
/// Throws InputError "<path>: line N: <what>".
[[noreturn]] void fail_at(const std::string& path, std::size_t line, const std::string& what);

/// The system's message for errno value `err`.
std::string errno_message(int err);

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}
bool is_blank(std::string_view s);
/// The text without a leading UTF-8 byte order mark (EF BB BF), which some editors write
/// at the start of a text file and which is not part of the data.
inline std::string_view without_bom(std::string_view text) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  return text.substr(0, kBom.size()) == kBom ? text.substr(kBom.size()) : text;
}
/// The extension of the file name, dot included, as spelled in the path ("" if none).
std::string extension_of(const std::string& path);
/// ASCII lower case.
std::string to_lower(std::string_view s);
/// The text without anything from `marker` on.
std::string_view strip_comment(std::string_view line, char marker);
/// Splits on whitespace into `out` (cleared first).
void split(std::string_view text, std::vector<std::string_view>& out);
/// A token for an error message: quoted, cut after 40 characters.
std::string quoted(std::string_view token);

/// Walks a text line by line with 1-based line numbers; a '\r' before '\n' is dropped.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text, std::size_t offset = 0) : text_(text), pos_(offset) {}

  /// The next line, or false at the end of the text.
  bool next(std::string_view* line);
  /// The next line that is not blank once a `comment` comment is removed; false at the end.
  bool next_content(std::string_view* line, char comment);

  std::size_t line_number() const { return line_; }
  /// Byte offset of the start of the next line.
  std::size_t offset() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

/// Walks a text token by token, tracking the line number of the last token.
class TokenCursor {
 public:
  TokenCursor(std::string_view text, std::size_t offset, std::size_t line)
      : text_(text), pos_(offset), line_(line) {}

  /// The next whitespace-separated token, or false at the end of the text.
  bool next(std::string_view* token);
  std::size_t line_number() const { return line_; }

 private:
  std::string_view text_;
  std::size_t pos_;
  std::size_t line_;
};

enum class NumberStatus { ok, malformed, non_finite };

/// Parses a whole token as a double. Underflow gives zero (or a denormal); overflow,
/// "inf" and "nan" give non_finite.
NumberStatus parse_double(std::string_view token, double* value);
/// Parses a whole token as a signed integer (an optional '+' is accepted).
bool parse_integer(std::string_view token, long long* value);

/// Appends `v` with 17 significant digits (round-trips exactly).
void append_double(std::string& out, double v);
/// Appends `v` in the fewest digits that read back as the same float.
void append_float(std::string& out, float v);
void append_int(std::string& out, long long v);

}  // namespace specsimp::io_detail
