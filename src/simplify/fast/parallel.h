// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the fast engine: a loop that may run on the partition's team (spin_team.h).
#include <cstddef>
#include <functional>

namespace specsimp::detail {

/// Calls body(i) for every i in [0, n), each once, on one thread or several. A body
/// writes only what its i owns, so the results do not depend on the threads.
using ParallelFor = std::function<void(size_t n, const std::function<void(size_t)>& body)>;

/// ParallelFor on the calling thread, in order.
inline void serial_for(size_t n, const std::function<void(size_t)>& body) {
  for (size_t i = 0; i < n; ++i) body(i);
}

}  // namespace specsimp::detail
