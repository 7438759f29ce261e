"""Fixtures of the Python package's tests: the repository's configs and data, and the
command-line tool they are checked against."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
CONFIGS = ROOT / "configs"
TUTORIAL = ROOT / "docs" / "tutorial"


def cli_path() -> pathlib.Path:
    return pathlib.Path(os.environ.get("SIDENOTCH_CLI", ROOT / "target" / "debug" / "sidenotch"))


@pytest.fixture(scope="session")
def cli():
    """Run the `sidenotch` binary; returns its stdout. Missing binary: a failure in CI
    (which builds it first), a skip elsewhere."""
    path = cli_path()
    if not path.is_file():
        if os.environ.get("CI"):
            pytest.fail(f"the sidenotch binary is not at {path} (set SIDENOTCH_CLI)")
        pytest.skip(f"the sidenotch binary is not at {path} (cargo build, or set SIDENOTCH_CLI)")

    def run(*args, cwd=None):
        p = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True, cwd=cwd)
        assert p.returncode == 0, p.stderr
        return p.stdout

    run.json = lambda *args, **kw: json.loads(run(*args, **kw))
    return run
