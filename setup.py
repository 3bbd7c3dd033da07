"""The compiled half of `pip install .`: CMake builds python/'s module, setuptools packages it.

Environment: VOLCAST_BUILD_DIR reuses a configured build tree (e.g. build/ci: only the module is
built there); without it, build/python is configured for the module alone (Release, no tests,
benchmarks or viewer). CMAKE_ARGS adds configure arguments (e.g. -DVOLCAST_CUDA=OFF).
"""

import os
import pathlib
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def configure(build_dir: pathlib.Path) -> None:
    args = [
        "cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
        "-DVOLCAST_PYTHON=ON", "-DVOLCAST_BUILD_TESTS=OFF", "-DVOLCAST_BUILD_BENCH=OFF",
        "-DVOLCAST_WEB=OFF", "-DVOLCAST_INSTALL=OFF", f"-DPython3_EXECUTABLE={sys.executable}",
    ]
    if shutil.which("ninja") and not (build_dir / "CMakeCache.txt").exists():
        args += ["-G", "Ninja"]
    args += shlex.split(os.environ.get("CMAKE_ARGS", ""))
    subprocess.check_call(args)


class CMakeBuild(build_ext):
    def build_extension(self, ext: Extension) -> None:
        given = os.environ.get("VOLCAST_BUILD_DIR")
        build_dir = pathlib.Path(given).resolve() if given else ROOT / "build" / "python"
        if not given or not (build_dir / "CMakeCache.txt").exists():
            configure(build_dir)
        jobs = str(os.cpu_count() or 1)
        subprocess.check_call(
            ["cmake", "--build", str(build_dir), "--target", "volcast_python", "-j", jobs]
        )
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        built = build_dir / "python" / "volcast" / target.name  # this interpreter's suffix
        if not built.exists():
            raise RuntimeError(f"{built} was not built (another Python's build tree?)")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, target)


setup(ext_modules=[Extension("volcast._volcast", sources=[])], cmdclass={"build_ext": CMakeBuild})
