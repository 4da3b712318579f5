// SPDX-License-Identifier: GPL-3.0-or-later
#include "text.h"

#include <specsimp/errors.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <system_error>

namespace specsimp::io_detail {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

[[noreturn]] void fail_at(const std::string& path, std::size_t line, const std::string& what) {
  throw InputError(path + ": line " + std::to_string(line) + ": " + what);
}

std::string errno_message(int err) { return std::system_category().message(err); }

std::string extension_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return path.substr(dot);
}

bool is_blank(std::string_view s) { return std::all_of(s.begin(), s.end(), is_space); }

std::string to_lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view strip_comment(std::string_view line, char marker) {
  const std::size_t p = line.find(marker);
  return p == std::string_view::npos ? line : line.substr(0, p);
}

void split(std::string_view text, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && is_space(text[i])) ++i;
    const std::size_t start = i;
    while (i < text.size() && !is_space(text[i])) ++i;
    if (i > start) out.push_back(text.substr(start, i - start));
  }
}

std::string quoted(std::string_view token) {
  constexpr std::size_t kMaxShown = 40;
  std::string t = printable(token.substr(0, kMaxShown));
  if (token.size() > kMaxShown) t += "...";
  return "'" + t + "'";
}

bool LineCursor::next(std::string_view* line) {
  if (pos_ >= text_.size()) return false;
  const std::size_t end = text_.find('\n', pos_);
  const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
  std::string_view l = text_.substr(pos_, stop - pos_);
  if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
  pos_ = end == std::string_view::npos ? text_.size() : end + 1;
  ++line_;
  *line = l;
  return true;
}

bool LineCursor::next_content(std::string_view* line, char comment) {
  std::string_view l;
  while (next(&l)) {
    l = strip_comment(l, comment);
    if (!is_blank(l)) {
      *line = l;
      return true;
    }
  }
  return false;
}

bool TokenCursor::next(std::string_view* token) {
  while (pos_ < text_.size() && is_space(text_[pos_])) {
    if (text_[pos_] == '\n') ++line_;
    ++pos_;
  }
  if (pos_ >= text_.size()) return false;
  const std::size_t start = pos_;
  while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
  *token = text_.substr(start, pos_ - start);
  return true;
}

namespace {

/// Drops one leading '+' unless another sign follows it; false for "+-1" and the like.
bool drop_plus(std::string_view* token) {
  if (token->empty() || token->front() != '+') return true;
  token->remove_prefix(1);
  return token->empty() || (token->front() != '-' && token->front() != '+');
}

}  // namespace

NumberStatus parse_double(std::string_view token, double* value) {
  if (!drop_plus(&token) || token.empty()) return NumberStatus::malformed;
  const char* begin = token.data();
  const char* end = begin + token.size();
  double v = 0.0;
  auto [ptr, ec] = std::from_chars(begin, end, v, std::chars_format::general);
  if (ptr != end) return NumberStatus::malformed;
  if (ec == std::errc::result_out_of_range) {
    // Overflow or underflow: tell them apart by the sign of the exponent.
    const std::size_t e = token.find_first_of("eE");
    const bool negative_exponent =
        e != std::string_view::npos && e + 1 < token.size() && token[e + 1] == '-';
    if (!negative_exponent) return NumberStatus::non_finite;
    *value = token.front() == '-' ? -0.0 : 0.0;
    return NumberStatus::ok;
  }
  if (ec != std::errc()) return NumberStatus::malformed;
  if (!std::isfinite(v)) return NumberStatus::non_finite;
  *value = v;
  return NumberStatus::ok;
}

bool parse_integer(std::string_view token, long long* value) {
  if (!drop_plus(&token) || token.empty()) return false;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

void append_double(std::string& out, double v) {
  char buffer[40];
  auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general, 17);
  out.append(buffer, ec == std::errc() ? ptr : buffer);
}

void append_float(std::string& out, float v) {
  char buffer[40];
  auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, ec == std::errc() ? ptr : buffer);
}

void append_int(std::string& out, long long v) {
  char buffer[24];
  auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, ec == std::errc() ? ptr : buffer);
}

}  // namespace specsimp::io_detail
