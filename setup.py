"""Builds the Python package rendeq (docs/python.md, "Installing"): src/python/rendeq/*.py, the module
_rendeq built by CMake, and the `rendeq` executable with its plot scripts inside the package
(rendeq/bin/rendeq, rendeq/share/rendeq/scripts: rendeq.converge runs it). Run through pip:
`python3 -m pip install --no-build-isolation .` (pyproject.toml)."""
import os
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


def version():
    """The project's version, from CMakeLists.txt's project() (the one place it is written)."""
    with open(os.path.join(ROOT, "CMakeLists.txt"), encoding="utf-8") as f:
        return re.search(r"project\(rendeq VERSION ([0-9.]+)", f.read()).group(1)


class CMakeBuild(build_ext):
    """Configures and builds with CMake in build_temp, then installs the components `python` (the
    module) and `cli` (the executable and its data) into the package directory."""

    def build_extension(self, ext):
        # RENDEQ_CMAKE_BUILD: an existing CMake build directory of this tree (scripts/build.sh passes
        # build/), built and installed from as it is configured; else a fresh one in build_temp.
        given = os.environ.get("RENDEQ_CMAKE_BUILD")
        build = os.path.abspath(given or os.path.join(self.build_temp, "cmake"))
        package = os.path.abspath(os.path.dirname(self.get_ext_fullpath(ext.name)))
        if not given:
            configure = ["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DBUILD_TESTING=OFF",
                         f"-DPython_EXECUTABLE={sys.executable}"]
            if shutil.which("ccache"):
                configure.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
            subprocess.run(configure, check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.run(["cmake", "--build", build, "--target", "_rendeq", "rendeq", "-j", jobs], check=True)
        for component in ("python", "cli"):
            subprocess.run(["cmake", "--install", build, "--component", component, "--prefix", package], check=True)


setup(
    version=version(),
    packages=["rendeq"],
    package_dir={"rendeq": "src/python/rendeq"},
    ext_modules=[Extension("rendeq._rendeq", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": "build-pip"}},  # beside CMake's build/, not inside it
    zip_safe=False,
)
