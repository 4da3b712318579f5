// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file abi.h
/// Eigen's memory layout as libspecsimp is built with it. Eigen objects cross the API
/// (meshes, sparse matrices, eigenvectors) and are freed or resized on the other side, so
/// a consumer must align and allocate them in the same way, whatever its -march or
/// sanitizer flags: heap blocks 64-aligned through Eigen's own allocator, fixed-size
/// members 16-aligned. The definitions EIGEN_MAX_ALIGN_BYTES=64 and
/// EIGEN_MAX_STATIC_ALIGN_BYTES=16 come with the CMake target specsimp::specsimp and with
/// `pkg-config --cflags specsimp`; compiled without them, a matrix allocated on one side
/// and freed on the other corrupts the heap, so that is refused here.

#include <Eigen/Core>

#if EIGEN_MAX_ALIGN_BYTES != 64 || EIGEN_DEFAULT_ALIGN_BYTES != 64 || \
    EIGEN_MAX_STATIC_ALIGN_BYTES != 16 || EIGEN_MALLOC_ALREADY_ALIGNED != 0
#error "specsimp: compile with -DEIGEN_MAX_ALIGN_BYTES=64 -DEIGEN_MAX_STATIC_ALIGN_BYTES=16 (link the CMake target specsimp::specsimp, or use pkg-config --cflags specsimp)"
#endif
