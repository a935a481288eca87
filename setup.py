# SPDX-License-Identifier: BSD-3-Clause
"""pip's build of isoplane: CMake configures and builds the tree (no tests, no benchmarks) and
installs its python, tools and (optionally) tables components into the package folder:

    isoplane/_isoplane*.so, __init__.py, __main__.py, _paths.py   the module
    isoplane/bin/isorender, tablegen, ...                        the tools
    isoplane/share/isoplane/tables/                              ISOPLANE_INSTALL_TABLES=ON only

so that the wheel is self-contained and relocatable (the tools find share/ beside their bin/).
Environment: ISOPLANE_INSTALL_TABLES=ON ships the standard set (82 MB; else each table is built
on first use in ~/.local/share/isoplane/tables), ISOPLANE_BUILD_JOBS=N (default: all cores),
ISOPLANE_CMAKE_ARGS="..." extra CMake arguments. ccache is used when installed.
"""
import os
import re
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE = os.path.dirname(os.path.abspath(__file__))


def project_version():
    with open(os.path.join(SOURCE, "CMakeLists.txt"), encoding="utf-8") as f:
        m = re.search(r"project\(isoplane VERSION ([0-9.]+)", f.read())
    if not m:
        raise RuntimeError("CMakeLists.txt: no project(isoplane VERSION ...) line")
    return m.group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        package = os.path.abspath(os.path.join(self.build_lib, "isoplane"))
        build = os.path.abspath(os.path.join(self.build_temp, "cmake"))
        tables = os.environ.get("ISOPLANE_INSTALL_TABLES", "OFF")
        configure = ["cmake", "-S", SOURCE, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                     "-DISOPLANE_BUILD_TESTS=OFF", "-DISOPLANE_BUILD_BENCH=OFF",
                     "-DISOPLANE_PYTHON=" + sys.executable,
                     "-DCMAKE_INSTALL_PREFIX=" + package,
                     "-DISOPLANE_PYTHON_INSTALL_DIR=" + os.path.dirname(package),
                     "-DISOPLANE_INSTALL_TABLES=" + tables]
        if shutil.which("ccache"):
            configure += ["-DCMAKE_C_COMPILER_LAUNCHER=ccache", "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"]
        configure += shlex.split(os.environ.get("ISOPLANE_CMAKE_ARGS", ""))
        jobs = os.environ.get("ISOPLANE_BUILD_JOBS") or str(os.cpu_count() or 1)
        subprocess.run(configure, check=True)
        subprocess.run(["cmake", "--build", build, "-j", jobs], check=True)
        for component in ["python", "tools"] + (["tables"] if tables.upper() in ("ON", "1", "YES", "TRUE") else []):
            subprocess.run(["cmake", "--install", build, "--component", component], check=True)
        if not os.path.isfile(os.path.join(package, "_paths.py")):
            raise RuntimeError("cmake --install wrote no isoplane/_paths.py: was the Python module built (pybind11-dev)?")


os.makedirs(os.path.join(SOURCE, "build-pip"), exist_ok=True)
setup(
    version=project_version(),
    ext_modules=[Extension("isoplane._isoplane", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    # setuptools' own build folders beside CMake's build/, not inside it.
    options={"build": {"build_base": "build-pip"}, "egg_info": {"egg_base": "build-pip"}},
    zip_safe=False,
)
