"""Ships the shared library inside the package: the build step copies libdose.so.1 (from
DOSE_LIBRARY, else ../build/ where `make` puts it) next to the modules, where dosing/_lib.py
looks for it after the build tree. Without a built library the package still installs and then
finds the system's libdose.so.1 (`make install`)."""
import os
import shutil

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
SONAME = "libdose.so.1"


class BuildPyShippingTheLibrary(build_py):
    def run(self):
        super().run()
        library = os.environ.get("DOSE_LIBRARY") or os.path.join(HERE, os.pardir, "build", SONAME)
        if os.path.exists(library):
            target = os.path.join(self.build_lib, "dosing", SONAME)
            shutil.copyfile(os.path.realpath(library), target)
            os.chmod(target, 0o755)


setup(cmdclass={"build_py": BuildPyShippingTheLibrary})
