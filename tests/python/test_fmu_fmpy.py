"""The four packaged FMUs in FMPy: validation, simulation with inputs against the library's own computation of
the same case, the misuse suite through FMPy's low-level API. (FMU states across processes: test_fmu_state.py.)"""
import pathlib
import subprocess

import numpy as np
import numpy.lib.recfunctions  # noqa: F401 (repack_fields)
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


def arrays(md3, md2):
    """FMI 3 array name -> the flat FMI 2 names of its elements (the same value references in order)."""
    by_vr = {v.valueReference: v.name for v in md2.modelVariables}
    return {v.name: [by_vr[v.valueReference + i] for i in range(int(np.prod(v.shape)))]
            for v in md3.modelVariables if v.shape}


def fmi3_inputs(sig, cols, md3, md2):
    """The flat input signals as FMI 3 sees them: an array input gets one column of shape (N,), its other
    elements at their start values."""
    starts = {v.name: float(v.start) for v in md2.modelVariables if v.start is not None and v.type == "Real"}
    flat = arrays(md3, md2)
    fields, data = [("time", float)], [sig["time"]]
    done = set()
    for name in cols:
        arr = next((a for a, names in flat.items() if name in names), None)
        if arr is None:
            fields.append((name, float))
            data.append(sig[name])
        elif arr not in done:
            done.add(arr)
            fields.append((arr, float, (len(flat[arr]),)))
            data.append(np.stack([sig[n] if n in cols else np.full(len(sig), starts[n]) for n in flat[arr]], axis=1))
    out = np.zeros(len(sig), dtype=fields)
    for (name, *_), col in zip(fields, data):
        out[name] = col
    return out


def fmi3_starts(starts, md3, md2):
    """Start values by flat name as FMI 3 sets them: an array as the list of all its elements."""
    md2_starts = {v.name: float(v.start) for v in md2.modelVariables if v.start is not None and v.type == "Real"}
    out = {}
    for arr, names in arrays(md3, md2).items():
        if any(n in starts for n in names):
            out[arr] = [starts.get(n, md2_starts[n]) for n in names]
    out.update({k: v for k, v in starts.items() if not any(k in n for n in arrays(md3, md2).values())})
    return out


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", MODELS)
def test_simulate_fmu_with_inputs_equals_the_library_computation(cli, fmus, tmp_path, unzip, version, model):
    sig, cols = inputs(model)
    starts = dict(STARTS[model])
    if version == "fmi3" and model == "KubirArm":
        # FMPy 0.3.32 stacks all continuous Float64 inputs into one table, so an array input cannot be driven
        # together with scalar ones ("all input arrays must have the same shape"): the set-points are held at
        # start values set through the array instead (test_fmu_state.py drives the array at every step).
        held = {n: float(sig[n][-1]) for n in cols if n.startswith("q_set[")}
        cols = {n: c for n, c in cols.items() if n not in held}
        sig = np.lib.recfunctions.repack_fields(sig[["time"] + list(cols)])
        starts.update(held)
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
    for k, v in starts.items():
        args += ["--start", f"{k}={v!r}"]
    subprocess.run(args, check=True, capture_output=True, text=True)
    ref = np.genfromtxt(ref_csv, delimiter=",", names=True, deletechars="")

    md = read_model_description(str(fmus[(version, model)]))
    md2 = read_model_description(str(fmus[("fmi2", model)]))
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type in ("Real", "Float64", "Integer", "Int32")]
    if version == "fmi3":
        # FMI 3: the joint vectors are arrays (q_set and q0 set as a whole)
        sig, starts = fmi3_inputs(sig, cols, md, md2), fmi3_starts(starts, md, md2)
    res = fmpy.simulate_fmu(str(fmus[(version, model)]), stop_time=1.0, output_interval=1e-3, input=sig,
                            start_values=starts, output=outputs)
    assert len(res) == len(ref) == 1001
    np.testing.assert_array_equal(res["time"], ref["time"])
    flat = arrays(md, md2) if version == "fmi3" else {}
    for name in outputs:
        # The FMU and the library run the same code on the same IEEE-754 numbers: equal, not close.
        if name in flat:
            assert res[name].shape == (1001, len(flat[name])), name
            for i, element in enumerate(flat[name]):
                np.testing.assert_array_equal(res[name][:, i], ref[element], err_msg=element)
        else:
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
    if version == "fmi2":
        assert status_of(lambda: fmu.setReal([vrs["q_set[1]"]], [float("nan")])) == ERROR
    else:
        assert status_of(lambda: fmu.setFloat64([vrs["q_set"]], [float("nan")] + [0.0] * 4)) == ERROR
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


def step_or_status(fmu, t, h):
    """"ok" after a completed doStep, else the status FMPy raised."""
    try:
        fmu.doStep(t, h)
        return "ok"
    except FMICallException as e:
        return e.status


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", MODELS)
def test_a_step_of_1e9_s_returns_at_once_refused_with_the_limit_or_evaluated(fmus, capsys, unzip, version, model):
    """KubirArm integrates in internal steps of at most 1 ms and takes at most 10^6 of them in one doStep: h = 1e9 s
    is discarded at once with the limit in the message and the instance stays usable; BipedGait evaluates its solved
    walk at the end point, so any h completes. (Termination, not speed: a hang would never get here.)"""
    fmu, vrs, _ = slave(fmus, version, model, unzip)
    fmu.instantiate()
    init(fmu, version)
    assert step_or_status(fmu, 0.0, 1e-3) == "ok"
    outcome = step_or_status(fmu, 1e-3, 1e9)
    log = capsys.readouterr().out
    DISCARD = 2
    if model == "KubirArm":
        assert outcome == DISCARD, (outcome, log)
        assert "1000000000" in log and "at most 1000000 are taken in one step" in log, log
        if version == "fmi2":
            # FMI 2 leaves the instance in stepFailed: the last successful time is the step's start
            assert fmu.getRealStatus(2) == 1e-3  # fmi2LastSuccessfulTime
        else:
            # FMI 3 stays in Step Mode: nothing of the refused step was kept, the next one continues from 1 ms
            assert step_or_status(fmu, 1e-3, 1e-3) == "ok"
    else:
        assert outcome == "ok", (outcome, log)
        get = fmu.getReal if version == "fmi2" else fmu.getFloat64
        assert np.isfinite(get([vrs["hip.x"], vrs["zmp.margin"]])).all()
    fmu.terminate()
    fmu.freeInstance()
    fmu.freeLibrary()


@pytest.mark.parametrize("version", VERSIONS)
def test_steps_a_few_ulp_off_1_ms_take_the_internal_steps_of_exact_ones(fmus, capsys, unzip, version):
    """A master that accumulates its time (t += h, h = (t + 1 ms) - t) sends steps a few ulp off 1 ms: KubirArm
    takes one internal step for each, as for an exact 1 ms (logEvents reports the count), and its outputs agree
    with an exact run within 1e-12 relative."""
    md = read_model_description(str(fmus[(version, "KubirArm")]))
    outs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type in ("Real", "Float64")]
    n_values = sum(int(np.prod(v.shape)) if v.shape else 1 for v in md.modelVariables
                   if v.causality == "output" and v.type in ("Real", "Float64"))
    payload = vrs_of(md)["payload.mass"]

    def run(accumulate):
        fmu, _, _ = slave(fmus, version, "KubirArm", unzip)
        fmu.instantiate()
        fmu.setDebugLogging(True, ["logEvents"])
        init(fmu, version)
        get = (lambda: fmu.getReal(outs)) if version == "fmi2" else (lambda: fmu.getFloat64(outs, nValues=n_values))
        setter = fmu.setReal if version == "fmi2" else fmu.setFloat64
        t, rows, hs = 0.0, [], []
        for k in range(300):
            setter([payload], [5.0 if k >= 100 else 0.0])
            h = ((t + 1e-3) - t) if accumulate else 1e-3
            hs.append(h)
            fmu.doStep(t, h)
            t = t + h if accumulate else (k + 1) * 1e-3
            rows.append(get())
        fmu.terminate()
        fmu.freeInstance()
        fmu.freeLibrary()
        return np.array(rows), hs, capsys.readouterr().out

    exact, _, log_exact = run(False)
    off, hs, log_off = run(True)
    assert any(h != 1e-3 for h in hs), "the accumulated steps are off 1 ms by some ulp"
    assert max(abs(h - 1e-3) for h in hs) < 1e-15
    for log in (log_exact, log_off):
        steps = [line for line in log.splitlines() if "internal steps of" in line]
        assert len(steps) == 300, log[-2000:]
        assert all(" 1 internal steps of " in line for line in steps), [s for s in steps if " 1 internal" not in s][:3]
    # relative to each output's magnitude over the run (an output crossing zero has no meaningful pointwise ratio)
    rel = np.max(np.abs(off - exact), axis=0) / np.maximum(np.max(np.abs(exact), axis=0), 1e-300)
    assert rel.max() < 1e-12, rel.max()


def vrs_of(md):
    return {v.name: v.valueReference for v in md.modelVariables}
