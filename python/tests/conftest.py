"""Shared fixtures: the repository root and the `tetherdyn` CLI to compare against."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _cli_path():
    env = os.environ.get("TETHERDYN_BIN")
    if env:
        return pathlib.Path(env)
    for p in (ROOT / "target/release/tetherdyn", ROOT / "target/debug/tetherdyn"):
        if p.exists():
            return p
    return None


def cli_exe() -> pathlib.Path:
    """The `tetherdyn` binary to compare against: $TETHERDYN_BIN, else target/release or
    target/debug. Missing, the tests that need it fail (CI builds it before pytest: .ci/run)."""
    exe = _cli_path()
    if exe is None or not exe.is_file():
        pytest.fail(
            f"no tetherdyn binary ({'TETHERDYN_BIN=' + str(exe) if exe else 'TETHERDYN_BIN not set'}): "
            "run `cargo build` (or `cargo build --release`) first, or set TETHERDYN_BIN",
            pytrace=False,
        )
    return exe


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def cli(tmp_path_factory):
    """Runs the CLI with --json in a fresh folder and returns (parsed JSON, output folder)."""
    exe = cli_exe()

    def run(*args):
        out = tmp_path_factory.mktemp("cli") / "out"
        p = subprocess.run(
            [str(exe), *args, "--json", "--out", str(out)],
            capture_output=True,
            text=True,
            cwd=ROOT,
        )
        assert p.returncode == 0, p.stderr
        return json.loads(p.stdout), out

    def error(*args):
        p = subprocess.run([str(exe), *args], capture_output=True, text=True, cwd=ROOT)
        assert p.returncode == 2, p.stderr
        line = p.stderr.strip()
        assert line.startswith("error: ") and "\n" not in line, line
        return line[len("error: "):]

    run.error = error
    return run
