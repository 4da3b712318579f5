// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: read_mesh on .ply input (fuzz/README.md).
#include <specsimp/io.h>

#include "fuzz_common.h"

SPECSIMP_MESH_READER_FUZZER("ply")
