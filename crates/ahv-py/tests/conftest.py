"""Shared fixtures: the default vehicle, its design-point trim, and the `ahv` command line
the golden tests compare against."""

from __future__ import annotations

import json
import os
import pathlib
import shutil
import subprocess

import pytest

import ahv

ROOT = pathlib.Path(__file__).resolve().parents[3]


def cli_path() -> str | None:
    """The `ahv` binary: $AHV_BIN (CI sets it; it must exist), else the workspace's
    target/{release,debug}/ahv, else one on PATH."""
    env = os.environ.get("AHV_BIN")
    if env:
        if not pathlib.Path(env).is_file():
            raise RuntimeError(f"AHV_BIN = {env} does not exist")
        return env
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "ahv"
        if p.is_file():
            return str(p)
    return shutil.which("ahv")


@pytest.fixture(scope="session")
def cli():
    path = cli_path()
    if path is None:
        pytest.skip("no `ahv` binary (cargo build -p ahv-cli, or set AHV_BIN)")

    def run(*args: str):
        out = subprocess.run([path, *args], check=True, capture_output=True, text=True)
        return json.loads(out.stdout)

    return run


@pytest.fixture(scope="session")
def vehicle():
    return ahv.Vehicle.default()


@pytest.fixture(scope="session")
def model(vehicle):
    return vehicle.model()


@pytest.fixture(scope="session")
def design(model):
    return model.trim(8.0, 25_000.0)


@pytest.fixture(scope="session")
def linear(design):
    return design.linearize()
