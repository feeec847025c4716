"""FMU state across processes, for both FMUs and both FMI versions, through FMPy's low-level API.

A run is driven with inputs that change at every step (set-points, base motion and payload of the arm; shoulder
wrenches of the gait). Mid-run the FMU state is taken and serialised (FMI 2: fmi2GetFMUstate +
fmi2SerializeFMUstate; FMI 3: fmi3GetFMUState + fmi3SerializeFMUState); the run continues in this process, and
another Python process (this file run as a script) instantiates the FMU afresh, deserialises the bytes, sets the
state and continues with the same inputs. Every real output after every step is compared bit for bit (IEEE-754
hex), as are the outputs read right after the state is set.
"""
import json
import math
import pathlib
import shutil
import subprocess
import sys

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

MODELS = ["BipedGait", "KubirArm"]
VERSIONS = ["fmi2", "fmi3"]
H = 1e-3
BEFORE = 150   # steps before the state is taken
AFTER = 150    # steps compared after it


def amplitude(name):
    """Amplitude of the input schedule per variable: small enough to stay in the joint and screw ranges."""
    if name.startswith("q_set"):
        return 0.05       # rad
    if name.startswith("base.acc"):
        return 1.0        # m/s2
    if name.startswith("base.omega"):
        return 0.1        # rad/s
    if name.startswith("base.alpha"):
        return 0.5        # rad/s2
    if name == "payload.mass":
        return 1.0        # kg, about 2 kg
    if ".force." in name:
        return 20.0       # N
    if ".moment." in name:
        return 3.0        # N m
    raise AssertionError(f"no input schedule for {name}")


def size(v):
    """The number of values of a variable (an FMI 3 array: its elements)."""
    return math.prod(v.shape) if v.shape else 1


def schedule(inputs, k):
    """Input values held over step k: start value + amplitude * a sine of the step, a different phase per input
    value (an FMI 3 array has one value per element, in the order of the FMI 2 scalars)."""
    vals = []
    for v in inputs:
        if v.start is None:
            starts = [0.0] * size(v)
        elif isinstance(v.start, (list, tuple)):
            starts = list(v.start)
        else:
            starts = str(v.start).split()
        for s in starts:
            start = 2.0 if v.name == "payload.mass" else float(s)
            vals.append(start + amplitude(v.name) * math.sin(0.013 * k + 0.7 * len(vals)))
    return vals


class Run:
    """One instance of a packaged FMU through FMPy's low-level classes, extracted into `unzipdir` (removed by
    close())."""

    def __init__(self, path, version, name, unzipdir):
        md = read_model_description(path)
        self.unzipdir = extract(path, unzipdir=str(unzipdir))
        self.version = version
        cls = FMU2Slave if version == "fmi2" else FMU3Slave
        token = md.guid if version == "fmi2" else md.instantiationToken
        self.fmu = cls(guid=token, unzipDirectory=self.unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                       instanceName=name)
        self.inputs = [v for v in md.modelVariables if v.causality == "input"]
        real_outputs = [v for v in md.modelVariables if v.causality == "output" and v.type in ("Real", "Float64")]
        self.outputs = [v.valueReference for v in real_outputs]
        self.n_values = sum(size(v) for v in real_outputs)
        assert self.outputs
        self.fmu.instantiate()

    def initialize(self):
        if self.version == "fmi2":
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()

    def set_inputs(self, k):
        vrs = [v.valueReference for v in self.inputs]
        vals = schedule(self.inputs, k)
        if self.version == "fmi2":
            self.fmu.setReal(vrs, vals)
        else:
            self.fmu.setFloat64(vrs, vals)

    def read(self):
        if self.version == "fmi2":
            values = self.fmu.getReal(self.outputs)
        else:
            values = self.fmu.getFloat64(self.outputs, nValues=self.n_values)
        return [float(x).hex() for x in values]

    def step(self, k):
        self.set_inputs(k)
        self.fmu.doStep(k * H, H)
        return self.read()

    def get_state_bytes(self):
        if self.version == "fmi2":
            st = self.fmu.getFMUstate()
            data = bytes(self.fmu.serializeFMUstate(st))
            self.fmu.freeFMUstate(st)
        else:
            st = self.fmu.getFMUState()
            data = bytes(self.fmu.serializeFMUState(st))
            self.fmu.freeFMUState(st)
        return data

    def set_state_bytes(self, data):
        if self.version == "fmi2":
            st = self.fmu.deSerializeFMUstate(data)
            self.fmu.setFMUstate(st)
            self.fmu.freeFMUstate(st)
        else:
            st = self.fmu.deserializeFMUState(data)
            self.fmu.setFMUState(st)
            self.fmu.freeFMUState(st)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        self.fmu.freeLibrary()
        shutil.rmtree(self.unzipdir, ignore_errors=True)


def continue_from(path, version, state_file):
    """The other process: a fresh instance, the deserialised state, the same inputs."""
    run = Run(path, version, "other", pathlib.Path(state_file).parent / "other")
    run.set_state_bytes(pathlib.Path(state_file).read_bytes())
    rows = [run.read()] + [run.step(k) for k in range(BEFORE, BEFORE + AFTER)]
    run.close()
    return rows


@pytest.fixture(scope="module")
def fmus(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("fmus")
    subprocess.run([str(cli), "fmu", "--out", str(out)], check=True, capture_output=True, text=True)
    return out


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", MODELS)
def test_a_serialised_state_continues_bit_for_bit_in_another_process(fmus, tmp_path, version, model):
    path = str(fmus / version / f"{model}.fmu")
    run = Run(path, version, "here", tmp_path / "here")
    run.initialize()
    for k in range(BEFORE):
        run.step(k)
    data = run.get_state_bytes()
    # framing of fmu/src/core.rs: the FMI state (u32) and the versioned session bytes of src/cosim/state.rs
    assert data[4:12] == b"BPCSTATE", data[:12]
    state_file = tmp_path / "state.bin"
    state_file.write_bytes(data)
    here = [run.read()] + [run.step(k) for k in range(BEFORE, BEFORE + AFTER)]
    # the run really moves after the state (a frozen output would make the comparison empty)
    assert len({tuple(r) for r in here}) > AFTER // 2
    run.close()
    proc = subprocess.run([sys.executable, __file__, path, version, str(state_file)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    there = json.loads(proc.stdout)
    assert len(there) == len(here)
    for k, (a, b) in enumerate(zip(here, there)):
        assert a == b, f"{model} {version}: outputs differ {k} steps after the state was set"


if __name__ == "__main__":
    print(json.dumps(continue_from(sys.argv[1], sys.argv[2], sys.argv[3])))
