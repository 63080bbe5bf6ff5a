"""The stub types what the module has: mypy's stubtest compares every name, signature and
default of mj_ilc/__init__.pyi with the installed module."""

import subprocess
import sys


def test_the_stub_matches_the_module():
    done = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "mj_ilc"], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stdout + done.stderr
