"""The four packaged FMUs in FMPy: validation, simulation with inputs against the library's own computation of
the same case, the misuse suite through FMPy's low-level API. (FMU states across processes: test_fmu_state.py.)"""
import pathlib
import subprocess

import numpy as np
import pytest
import fmpy
from fmpy.validation import validate_fmu
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

MODELS = ["BipedGait", "KubirArm"]
VERSIONS = ["fmi2", "fmi3"]


@pytest.fixture(scope="session")
def fmus(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("fmus")
    subprocess.run([str(cli), "fmu", "--out", str(out)], check=True, capture_output=True, text=True)
    paths = {(v, m): out / v / f"{m}.fmu" for v in VERSIONS for m in MODELS}
    for p in paths.values():
        assert p.is_file(), p
    return paths


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", MODELS)
def test_fmpy_validate_finds_no_problem(fmus, version, model):
    problems = validate_fmu(str(fmus[(version, model)]))
    assert problems == [], problems


def inputs(model):
    """Piecewise-linear inputs without time events (FMPy then keeps the regular communication grid)."""
    t = np.array([0.0, 0.05, 0.3, 0.6, 1.0])
    if model == "KubirArm":
        cols = {
            "q_set[2]": [0.0, 0.0, 0.4, 0.4, 0.2],
            "q_set[3]": [0.0, 0.0, 0.3, 0.3, 0.1],
            "payload.mass": [0.0, 0.0, 2.0, 2.0, 5.0],
            "base.acc.x": [0.0, 0.5, -0.5, 0.2, 0.0],
            "base.acc.z": [0.0, 1.0, 0.0, -1.0, 0.0],
        }
    else:
        cols = {
            "wrench_L.force.z": [0.0, -20.0, -40.0, -40.0, -10.0],
            "wrench_R.force.z": [0.0, -10.0, -40.0, -30.0, -10.0],
            "wrench_L.force.x": [0.0, 5.0, 0.0, -5.0, 0.0],
            "wrench_R.moment.y": [0.0, 1.0, 2.0, 0.0, -1.0],
        }
    dtype = [("time", float)] + [(n, float) for n in cols]
    sig = np.array(list(zip(t, *cols.values())), dtype=dtype)
    return sig, cols


STARTS = {"BipedGait": {"S_x": 0.3, "H_b": -0.02}, "KubirArm": {"q0[2]": 0.05, "q0[4]": 1.5}}


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", MODELS)
def test_simulate_fmu_with_inputs_equals_the_library_computation(cli, fmus, tmp_path, unzip, version, model):
    sig, cols = inputs(model)
    csv_in = tmp_path / "inputs.csv"
    with open(csv_in, "w") as f:
        f.write(",".join(["time"] + list(cols)) + "\n")
        for row in sig:
            f.write(",".join(repr(float(x)) for x in row) + "\n")
    ref_csv = tmp_path / "reference.csv"
    # The library run reads the robot data shipped inside this very FMU.
    resources = pathlib.Path(unzip(fmus[(version, model)])) / "resources"
    args = [str(cli), "fmu", "--reference", model, "--stop-time", "1.0", "--interval", "1e-3",
            "--input-csv", str(csv_in), "--csv", str(ref_csv), "--resources", str(resources)]
    for k, v in STARTS[model].items():
        args += ["--start", f"{k}={v!r}"]
    subprocess.run(args, check=True, capture_output=True, text=True)
    ref = np.genfromtxt(ref_csv, delimiter=",", names=True, deletechars="")

    md = read_model_description(str(fmus[(version, model)]))
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type in ("Real", "Float64", "Integer", "Int32")]
    res = fmpy.simulate_fmu(str(fmus[(version, model)]), stop_time=1.0, output_interval=1e-3, input=sig,
                            start_values=STARTS[model], output=outputs)
    assert len(res) == len(ref) == 1001
    np.testing.assert_array_equal(res["time"], ref["time"])
    for name in outputs:
        # The FMU and the library run the same code on the same IEEE-754 numbers: equal, not close.
        np.testing.assert_array_equal(res[name], ref[name], err_msg=name)


def slave(fmus, version, model, unzip, guid=None):
    path = str(fmus[(version, model)])
    md = read_model_description(path)
    unzipdir = unzip(path)
    cls = FMU2Slave if version == "fmi2" else FMU3Slave
    token = guid or (md.guid if version == "fmi2" else md.instantiationToken)
    fmu = cls(guid=token, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="inst")
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    return fmu, vrs, unzipdir


def init(fmu, version):
    if version == "fmi2":
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
    else:
        fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()


def status_of(call):
    with pytest.raises(FMICallException) as e:
        call()
    return e.value.status


@pytest.mark.parametrize("version", VERSIONS)
def test_misuse_through_the_low_level_api_gets_the_prescribed_statuses(fmus, unzip, version):
    ERROR = 3
    # Wrong GUID / token: instantiation fails (NULL), the host gets an exception, no crash.
    fmu, vrs, _ = slave(fmus, version, "KubirArm", unzip, guid="{00000000-0000-0000-0000-000000000000}")
    with pytest.raises(Exception):
        fmu.instantiate()
    fmu.freeLibrary()

    fmu, vrs, unzipdir = slave(fmus, version, "KubirArm", unzip)
    fmu.instantiate()
    # doStep before initialisation.
    assert status_of(lambda: fmu.doStep(0.0, 1e-3)) == ERROR
    fmu.reset()
    init(fmu, version)
    # Invalid value reference.
    assert status_of(lambda: fmu.getReal([100000]) if version == "fmi2" else fmu.getFloat64([100000])) == ERROR
    fmu.reset()
    init(fmu, version)
    # NaN input.
    setter = fmu.setReal if version == "fmi2" else fmu.setFloat64
    assert status_of(lambda: setter([vrs["q_set[1]"]], [float("nan")])) == ERROR
    fmu.reset()
    init(fmu, version)
    # h <= 0.
    assert status_of(lambda: fmu.doStep(0.0, 0.0)) == ERROR
    fmu.reset()
    init(fmu, version)
    # A jump of the communication point.
    fmu.doStep(0.0, 1e-3)
    assert status_of(lambda: fmu.doStep(0.5, 1e-3)) == ERROR
    fmu.reset()
    init(fmu, version)
    fmu.doStep(0.0, 1e-3)
    fmu.terminate()
    # A second terminate.
    assert status_of(lambda: fmu.terminate()) == ERROR
    fmu.freeInstance()
    fmu.freeLibrary()

    # Missing resources: instantiate fails with a clear message, no crash.
    fmu2, _, unzip2 = slave(fmus, version, "KubirArm", unzip)
    (pathlib.Path(unzip2) / "resources" / "kubir2.toml").unlink()
    with pytest.raises(Exception):
        fmu2.instantiate()
    fmu2.freeLibrary()
