"""The build step pyproject.toml cannot say: build libsvcvv.so with the
repository's Makefile and put it inside the package.

When this directory sits in the repository (python/ beside the Makefile and
host_sim/lib/svcvv.h), `make -C <repo> lib` runs (a no-op when the library
is up to date) and build/host/libsvcvv.so is copied to svcvv/libsvcvv.so in
the wheel, which is then tagged for this platform. Elsewhere (a copy of
python/ alone) the package is built without the library and says so; it then
needs SVCVV_LIB at run time (docs/python.md, "Install").
"""

import os
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
LIB = os.path.join(REPO, "build", "host", "libsvcvv.so")


def in_repo():
    return (os.path.isfile(os.path.join(REPO, "Makefile"))
            and os.path.isfile(os.path.join(REPO, "host_sim", "lib", "svcvv.h")))


class BuildWithLib(build_py):
    def run(self):
        super().run()
        if not in_repo():
            self.warn("svcvv: %s is not the repository (no Makefile and host_sim/lib/svcvv.h): "
                      "the package is built WITHOUT libsvcvv.so; set SVCVV_LIB to a built "
                      "library at run time" % REPO)
            return
        self.announce("svcvv: make -C %s lib" % REPO, level=2)
        subprocess.check_call(["make", "-C", REPO, "lib"])
        dst = os.path.join(self.build_lib, "svcvv", "libsvcvv.so")
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        shutil.copyfile(LIB, dst)


class PlatformDistribution(Distribution):
    # the wheel holds a shared library: tag it for this platform, not py3-none-any
    def has_ext_modules(self):
        return in_repo()


setup(cmdclass={"build_py": BuildWithLib}, distclass=PlatformDistribution)
