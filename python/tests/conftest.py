"""What the tests of the Python module share: the checkout, the command line's binary."""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli():
    """The command line built from the same checkout (`cargo build --release` or the README's
    test command builds it); MJ_ILC_BIN names another."""
    path = pathlib.Path(os.environ.get("MJ_ILC_BIN", REPO / "target" / "release" / "mj_ilc"))
    if not path.is_file():
        pytest.fail(f"{path}: no mj_ilc binary; build it first (cargo build --release)")

    def run(*args, cwd=REPO, check=True):
        done = subprocess.run(
            [str(path), *map(str, args)], cwd=cwd, capture_output=True, text=True
        )
        if check and done.returncode != 0:
            raise AssertionError(f"mj_ilc {' '.join(map(str, args))}: {done.stderr}")
        return done

    return run


@pytest.fixture
def in_repo(monkeypatch):
    """Runs the test from the checkout's root, where the scenario files name their models."""
    monkeypatch.chdir(REPO)
    return REPO
