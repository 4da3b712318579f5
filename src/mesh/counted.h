// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file counted.h
/// Private helper of repair.cpp and prepare.cpp: a count with its noun in the right number
/// ("1 face", "2 faces") for the repair summaries and the refusals.

#include <specsimp/mesh.h>

#include <string>

namespace specsimp::detail {

/// `n`, a space and `one` when n is 1, `many` otherwise.
inline std::string counted(Index n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace specsimp::detail
