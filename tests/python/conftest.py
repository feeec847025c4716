"""Shared fixtures of the host and peer tests: paths of the release binary and of the repository, and FMU
extraction that cleans up after itself."""
import pathlib
import shutil
import tempfile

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


@pytest.fixture
def unzip(tmp_path):
    """`unzip(fmu)` -> directory: the FMU extracted into a new directory under this test's tmp_path, removed when
    the test ends, passed or failed. (FMPy's `extract(fmu)` without a directory makes a `tempfile.mkdtemp()` that
    nothing removes: such extractions once filled the disk.)"""
    from fmpy import extract

    made = []

    def extract_into_tmp(fmu):
        d = tempfile.mkdtemp(prefix="unzipped-", dir=tmp_path)
        made.append(d)
        return extract(str(fmu), unzipdir=d)

    yield extract_into_tmp
    for d in made:
        shutil.rmtree(d, ignore_errors=True)
