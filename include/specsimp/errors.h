// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file errors.h
/// Exceptions thrown at the specsimp API boundary.
///
/// Policy: bad input (files, meshes, parameters) raises a typed exception with a
/// one-line message naming the problem and where it is. The library never prints
/// and never calls exit. Expected refusals (an illegal collapse) are return values.

#include <stdexcept>
#include <string>
#include <string_view>

namespace specsimp {

/// Base class of every exception specsimp throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The input (file or mesh) cannot be used: unreadable, malformed, non-manifold...
class InputError : public Error {
 public:
  using Error::Error;
};

/// A parameter is out of its documented range (k larger than the mesh, target <= 0...).
class ParameterError : public Error {
 public:
  using Error::Error;
};

/// A numerical procedure failed (eigensolver did not converge, factorization failed).
class NumericalError : public Error {
 public:
  using Error::Error;
};

/// The caller cancelled the run (SimplifyOptions::progress returned false). Nothing
/// the run would have returned exists.
class Cancelled : public Error {
 public:
  using Error::Error;
};

/// `text` safe to print on a terminal or in a log: control bytes (C0, DEL, and the C1
/// controls U+0080-U+009F) and bytes that are not valid UTF-8 become "\xNN", so a file
/// name or a token quoted from a file can neither send escape sequences to the terminal
/// nor start a line of its own. Valid UTF-8 text is kept.
std::string printable(std::string_view text);

}  // namespace specsimp

/// Internal invariant check; compiled out when SPECSIMP_NO_ASSERT is defined.
#ifndef SPECSIMP_NO_ASSERT
#define SPECSIMP_ASSERT(cond, msg)                                                  \
  do {                                                                              \
    if (!(cond))                                                                    \
      throw ::specsimp::Error(std::string("internal error: ") + (msg) + " (" #cond \
                              ") at " __FILE__ ":" + std::to_string(__LINE__));     \
  } while (0)
#else
#define SPECSIMP_ASSERT(cond, msg) \
  do {                             \
  } while (0)
#endif
