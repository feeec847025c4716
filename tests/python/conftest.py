"""Shared fixtures of the host and peer tests: paths of the release binary and of the repository."""
import pathlib
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = ROOT / "target" / "release" / "biped-cosim"


@pytest.fixture(scope="session")
def cli():
    assert BIN.exists(), f"{BIN} missing: run `cargo build --release --workspace` first"
    return BIN


@pytest.fixture(scope="session")
def root():
    return ROOT
