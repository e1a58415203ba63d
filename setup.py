"""Builds frdp._core with the repository's CMake project (pybind11 from Debian's
pybind11-dev) and puts it into the frdp package; the rest is pyproject.toml."""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        source = os.path.dirname(os.path.abspath(__file__))
        build = os.path.abspath(os.path.join(self.build_temp, "cmake"))
        target = os.path.dirname(os.path.abspath(self.get_ext_fullpath(ext.name)))
        os.makedirs(build, exist_ok=True)
        jobs = os.environ.get("FRDP_BUILD_JOBS", "2")
        launcher = [f"-DCMAKE_{lang}_COMPILER_LAUNCHER=ccache" for lang in ("C", "CXX")
                    if shutil.which("ccache")]
        subprocess.check_call([
            "cmake", "-S", source, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
            f"-DPython_EXECUTABLE={sys.executable}", "-DFRDP_BUILD_TESTS=OFF",
            "-DFRDP_BUILD_BENCH=OFF", "-DFRDP_PYTHON=ON", *launcher])
        subprocess.check_call(["cmake", "--build", build, "--target", "_core", f"-j{jobs}"])
        built = os.path.join(build, "python", "frdp")
        os.makedirs(target, exist_ok=True)
        for f in os.listdir(built):
            if f.startswith("_core") and f.endswith(".so"):
                self.copy_file(os.path.join(built, f), os.path.join(target, f))
        # The data the core reads by name, installed with the package (frdp/__init__.py
        # points the core at it), so the package does not need the source tree.
        for sub, suffix in (("grids", ".toml"), ("models/frozen_lake", ".txt"),
                            ("models/safety", ".toml")):
            dest = os.path.join(target, "data", sub)
            os.makedirs(dest, exist_ok=True)
            for f in sorted(os.listdir(os.path.join(source, sub))):
                if f.endswith(suffix):
                    self.copy_file(os.path.join(source, sub, f), os.path.join(dest, f))


setup(ext_modules=[CMakeExtension("frdp._core")], cmdclass={"build_ext": CMakeBuild})
