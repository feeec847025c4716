"""BipedGait in a process forked after its walk solve ran on both cores: Python's `multiprocessing` forks by
default on Linux, and a forked child has none of the parent's thread-pool threads. The child's
ExitInitializationMode must still solve the walk (on threads started for it) and give the parent's outputs, bit
for bit, and not hang waiting for threads that do not exist."""
import multiprocessing as mp
import subprocess

import pytest


@pytest.fixture(scope="module")
def fmu2(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("fmus")
    subprocess.run([str(cli), "fmu", "--out", str(out), "--model", "BipedGait"], check=True,
                   capture_output=True)
    return out / "fmi2" / "BipedGait.fmu"


def outputs_after_init(fmu, unzipdir):
    """Every output of BipedGait after ExitInitializationMode, by name."""
    from fmpy import read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(fmu))
    f = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName="fork")
    f.instantiate()
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    outs = [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    values = f.getReal([v.valueReference for v in outs])
    f.terminate()
    f.freeInstance()
    return {v.name: x for v, x in zip(outs, values)}


def child(fmu, unzipdir, queue):
    queue.put(outputs_after_init(fmu, unzipdir))


def test_a_forked_child_solves_the_walk_as_the_parent_did(fmu2, unzip):
    d = unzip(fmu2)
    # the parent solves first: the thread pool now runs in the parent
    parent = outputs_after_init(fmu2, d)
    ctx = mp.get_context("fork")
    queue = ctx.Queue()
    p = ctx.Process(target=child, args=(fmu2, d, queue))
    p.start()
    try:
        got = queue.get(timeout=120)
    finally:
        p.join(timeout=30)
        if p.is_alive():
            p.kill()
    assert p.exitcode == 0
    assert len(got) > 50
    assert got == parent
