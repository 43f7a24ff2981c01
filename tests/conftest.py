"""Shared fixtures: the ``busdyn`` command-line binary for the parity tests."""

from __future__ import annotations

import os
import subprocess
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Cli:
    """The ``busdyn`` binary."""

    exe: Path

    def run(
        self, *args: str | os.PathLike[str], ok: bool = True
    ) -> subprocess.CompletedProcess[str]:
        """Run ``busdyn ARGS``; with ``ok``, fail the test unless it exits with 0."""
        argv = [str(self.exe), *map(str, args)]
        proc = subprocess.run(argv, capture_output=True, text=True, timeout=600, check=False)
        if ok and proc.returncode != 0:
            pytest.fail(f"{' '.join(argv)} exited {proc.returncode}:\n{proc.stderr}")
        return proc


def _find_cli() -> Path | None:
    env = os.environ.get("BUSDYN_CLI")
    if env:
        return Path(env)
    for profile in ("release", "debug"):
        exe = ROOT / "target" / profile / "busdyn"
        if exe.is_file():
            return exe
    return None


@pytest.fixture(scope="session")
def cli() -> Cli:
    """$BUSDYN_CLI, else target/release/busdyn, else target/debug/busdyn; a test fails without it."""
    exe = _find_cli()
    if exe is None or not exe.is_file():
        pytest.fail(
            "the busdyn CLI binary was not found: build it with "
            "`cargo build --release -p busdyn-cli` or set BUSDYN_CLI to its path"
        )
    return Cli(exe)
