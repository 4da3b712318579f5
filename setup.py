# SPDX-License-Identifier: GPL-3.0-or-later
"""The build of the Python package (pyproject.toml names setuptools as the backend).

The compiled part, specsimp._specsimp, and libspecsimp are built by the project's CMake
(option SPECSIMP_PYTHON_WHEEL: only the module and the library, Release) and installed
into the package directory, where the module finds the library by RPATH $ORIGIN.

Environment:
  SPECSIMP_WHEEL_BUILD_DIR  CMake build directory to use and keep (default: under
                            setuptools' build_temp); a second build there is incremental
  SPECSIMP_CMAKE_ARGS       more CMake arguments, e.g. "-DSPECSIMP_ARCH=none"
  CMAKE_BUILD_PARALLEL_LEVEL  compile jobs (default: the number of cores)
"""

import os
import re
import shlex
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


def project_version():
    """The version of project() in CMakeLists.txt, the one place it is written."""
    with open(os.path.join(ROOT, "CMakeLists.txt"), encoding="utf-8") as f:
        match = re.search(r"project\(specsimp VERSION ([0-9.]+)", f.read())
    if not match:
        raise RuntimeError("CMakeLists.txt: no project(specsimp VERSION ...)")
    return match.group(1)


class CMakeBuild(build_ext):
    """Builds the extension with CMake instead of compiling its (empty) source list."""

    def build_extension(self, ext):
        build_dir = os.environ.get("SPECSIMP_WHEEL_BUILD_DIR") or os.path.join(
            os.path.abspath(self.build_temp), "cmake")
        # The package directory that will hold _specsimp*.so: install with its parent as
        # the prefix (the component's destination is specsimp/).
        package_dir = os.path.dirname(os.path.abspath(self.get_ext_fullpath(ext.name)))
        configure = ["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                     "-DSPECSIMP_PYTHON_WHEEL=ON", "-DSPECSIMP_BUILD_PYTHON=ON",
                     "-DSPECSIMP_BUILD_TESTS=OFF", "-DSPECSIMP_BUILD_BENCH=OFF",
                     f"-DPython3_EXECUTABLE={sys.executable}"]
        try:
            import pybind11  # the build requirement; Debian's python3-pybind11 has it too
            configure.append(f"-Dpybind11_DIR={pybind11.get_cmake_dir()}")
        except ImportError:
            pass  # CMake finds pybind11-dev's config by itself
        configure += shlex.split(os.environ.get("SPECSIMP_CMAKE_ARGS", ""))
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 2)
        subprocess.run(configure, check=True)
        subprocess.run(["cmake", "--build", build_dir, "--target", "_specsimp", "-j", jobs],
                       check=True)
        subprocess.run(["cmake", "--install", build_dir, "--component", "wheel", "--prefix",
                        os.path.dirname(package_dir)], check=True)
        if not os.path.exists(self.get_ext_fullpath(ext.name)):
            raise RuntimeError(f"CMake installed no {self.get_ext_fullpath(ext.name)} "
                               f"(is {sys.executable} the interpreter CMake built for?)")


setup(
    version=project_version(),
    ext_modules=[Extension("specsimp._specsimp", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    # setuptools' own build directory beside CMake's (build/ holds `make`'s build tree).
    options={"build": {"build_base": os.path.join("build", "python-package")}},
)
