// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the library: how far the moves made after a simplification (the spectral
// polish's steps, the own-part moves) may turn or shrink a face of the output.

namespace specsimp::detail {

/// A move is refused when a face turns by this much (cosine of the angle between its
/// normals before and after) or keeps less than this share of its area.
constexpr double kMinFacingCosine = 0.5;
constexpr double kMinAreaShare = 0.25;

}  // namespace specsimp::detail
