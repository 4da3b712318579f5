// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file file.h
/// Private to the io module: whole-file reading with the input rules every reader shares.
#include <cstdint>
#include <string>

namespace specsimp::io_detail {

/// The largest input file read (16 GiB): every reader allocates at most a small multiple
/// of the file's size, so this bounds a read's memory.
constexpr std::uint64_t kMaxInputBytes = std::uint64_t{16} << 30;

/// Reads a whole regular file (symlinks followed). Throws InputError naming the path when
/// it cannot be opened or read, is a directory, a device, a FIFO or a socket (which could
/// block or never end), or is larger than kMaxInputBytes. Reads no more than the size the
/// file had when opened.
std::string read_file_bytes(const std::string& path);

/// The rename(2) write_files_atomic uses to put outputs in place and to undo that.
using RenameFunction = int (*)(const char* from, const char* to);
/// For tests: makes write_files_atomic rename with `rename` (nullptr: rename(2) again), to
/// make a rename fail as a busy target (a bind-mounted file) does.
void set_rename_for_testing(RenameFunction rename);

}  // namespace specsimp::io_detail
