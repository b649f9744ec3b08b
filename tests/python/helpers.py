"""Shared set-up of the Python tests: paths, a small fixture store, running a script."""
import os
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PLOTS = os.path.join(ROOT, "analysis", "plots")
sys.path.insert(0, os.path.join(ROOT, "python"))
sys.path.insert(0, PLOTS)
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

import make_fixture  # noqa: E402

SMALL_A = (0.61, 2.74, 8.0, 16.1)
SMALL_BO = (0, 10, 30, 50, 80)


def small_store(directory, a_values=SMALL_A, bo_values=SMALL_BO, n=150, **kw):
    """A paper-small-like store (seeds 2 and 3 at a = 0.61 and 2.74), small enough for a test."""
    path = os.path.join(directory, "fixture.h5")
    return make_fixture.paper_small(path, n, a_values=a_values, bo_values=bo_values, **kw)


def run_script(name, *args, cwd=None):
    return subprocess.run([PYTHON, os.path.join(PLOTS, name), *args], capture_output=True, text=True, cwd=cwd,
                          timeout=300)


class TempDir:
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="talus-py-")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()
