# SPDX-License-Identifier: GPL-3.0-or-later
"""The exceptions of specsimp: one class per kind of the library's errors
(include/specsimp/errors.h), each with the library's one-line message."""


class Error(Exception):
    """Base class of every exception specsimp raises on purpose."""


class InputError(Error, ValueError):
    """The input (file, mesh or array) cannot be used: unreadable, malformed, wrong
    shape or dtype, NaN or infinite coordinates, face indices out of range,
    non-manifold..."""


class ParameterError(Error, ValueError):
    """A parameter is out of its documented range (k larger than the mesh, a target
    not below the input's size...)."""


class NumericalError(Error, RuntimeError):
    """A numerical procedure failed (the eigensolver did not converge, a factorization
    failed)."""


class Cancelled(Error, RuntimeError):
    """simplify() was cancelled by its progress callable (it returned False). A Ctrl-C
    raises KeyboardInterrupt instead."""
