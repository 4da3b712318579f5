// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/version.h>

namespace specsimp {

const char* version() { return SPECSIMP_VERSION_STRING; }

}  // namespace specsimp
