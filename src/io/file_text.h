#pragma once
// Private to the io module: whole-file reading and whitespace tokenising shared by the
// mesh and Matrix Market readers.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace specsimp::io_detail {

/// Throws InputError "<path>: <what>".
[[noreturn]] void fail(const std::string& path, const std::string& what);
/// Throws InputError "<path>: line N: <what>".
[[noreturn]] void fail_at(const std::string& path, std::size_t line, const std::string& what);
/// Reads a whole file. Throws InputError naming the path if it cannot be read.
std::string read_file_bytes(const std::string& path);
bool is_space(char c);
/// Splits on whitespace into `out` (cleared first).
void split(std::string_view text, std::vector<std::string_view>& out);

}  // namespace specsimp::io_detail
