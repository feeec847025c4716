"""A third FMI host: fmu-manipulation-toolbox 2.0's `fmucontainer` builds one FMU of the walking system,
BipedGait carrying two KubirArm arms, wired as the SSP wires them: the gait's shoulder motion drives each arm's
base, each arm's shoulder wrench goes back to the gait. FMPy validates the container and simulates it for 1 s.

Connections and parameter values are not retyped here: they are read from the SSP that `biped-cosim ssp` writes
(SystemStructure.ssd and the .ssv files), whose names come from the models' variable handles
(`biped_cosim::cosim::ssp::connections`). What the toolbox reports while building, and why the remaining
messages are harmless: README, "A third host: fmu-manipulation-toolbox"."""
import json
import pathlib
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"
OSP = "{http://opensimulationplatform.com/SSP/OSPAnnotations}"
FMUCONTAINER = pathlib.Path(sys.executable).parent / "fmucontainer"
STOP = 1.0


def read_system(ssp):
    """Components (name -> FMU file in the SSP), connections, start values per component and the step of the
    SSP written by `biped-cosim ssp`."""
    with zipfile.ZipFile(ssp) as z:
        ssd = ET.fromstring(z.read("SystemStructure.ssd"))
        components, starts = {}, {}
        for c in ssd.iter(f"{SSD}Component"):
            components[c.get("name")] = c.get("source")
            values = []
            for b in c.iter(f"{SSD}ParameterBinding"):
                ssv = ET.fromstring(z.read(b.get("source")))
                for p in ssv.iter(f"{SSV}Parameter"):
                    v = p[0]
                    values.append((p.get("name"), v.tag.split("}")[1], v.get("value")))
            starts[c.get("name")] = values
        connections = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
                       for c in ssd.iter(f"{SSD}Connection")]
        step = float(next(ssd.iter(f"{OSP}FixedStepAlgorithm")).get("baseStepSize"))
        fmus = {src: z.read(src) for src in set(components.values())}
    return components, connections, starts, step, fmus


@pytest.fixture(scope="module")
def container(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("fmucontainer")
    subprocess.run([str(cli), "ssp", "--fmi", "2", "--experiment", "1", "--out", str(d / "ssp")], check=True,
                   capture_output=True, text=True)
    components, connections, starts, step, fmus = read_system(d / "ssp" / "CarryPayload.ssp")
    for src, data in fmus.items():
        (d / pathlib.Path(src).name).write_bytes(data)
    # Each component an embedded FMU named after it; both arms are instances of the one KubirArm.fmu.
    name = {c: f"{c}.fmu" for c in components}
    assembly = {
        "name": "CarryPayload.fmu",
        "step_size": step,
        "auto_link": False,
        "fmu": [name[c] for c in components],
        "path": {name[c]: pathlib.Path(src).name for c, src in components.items()},
        "link": [[name[a], pa, name[b], pb] for a, pa, b, pb in connections],
        "start": [[name[c], n, value] for c, values in starts.items() for n, _, value in values],
    }
    (d / "CarryPayload.json").write_text(json.dumps(assembly, indent=1))
    r = subprocess.run([str(FMUCONTAINER), "-fmu-directory", str(d), "-container", "CarryPayload.json"],
                       capture_output=True, text=True, timeout=600)
    log = r.stdout + r.stderr
    assert r.returncode == 0, log
    path = d / "CarryPayload.fmu"
    assert path.is_file(), log
    return {"path": path, "log": log, "connections": connections, "components": components, "step": step,
            "starts": starts}


def test_the_container_embeds_the_gait_and_both_arms_wired_as_the_ssp(container):
    assert set(container["components"]) == {"gait", "left", "right"}
    # 9 shoulder-motion and 6 wrench connections per arm, as cosim::ssp::connections declares.
    assert len(container["connections"]) == 30
    for arm in ("left", "right"):
        to_arm = [c for c in container["connections"] if c[0] == "gait" and c[2] == arm]
        back = [c for c in container["connections"] if c[0] == arm and c[2] == "gait"]
        assert len(to_arm) == 9 and len(back) == 6, (arm, to_arm, back)
    # The container keeps each link as a local variable named after its source, `<component>.<connector>`.
    from fmpy import read_model_description

    md = read_model_description(str(container["path"]))
    local = {v.name for v in md.modelVariables if v.causality == "local"}
    assert local == {f"{a}.{pa}" for a, pa, _, _ in container["connections"]}, local


def test_only_the_explained_messages_remain(container):
    """The toolbox's ERROR lines are of the two kinds the README explains, on the variables named there."""
    errors = [l for l in container["log"].splitlines() if l.startswith("ERROR")]
    unexplained = []
    for line in errors:
        # The arms' set-points q_set[1..6] and q0[1..6] are structured scalars (FMI 2 has no arrays); the
        # toolbox groups them into an "array aggregate" it cannot expose at an FMI 2 container's boundary, and
        # exposes the scalars themselves instead.
        if re.search(r"Cannot expose FMI-2 array aggregate '[\w.]+'", line):
            continue
        unexplained.append(line)
    assert not unexplained, "\n".join(unexplained) + "\n---\n" + container["log"]


def test_fmpy_validates_the_container(container):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(container["path"])) == []


def test_fmpy_simulates_the_container_for_1_s_with_finite_outputs(container):
    from fmpy import read_model_description, simulate_fmu

    md = read_model_description(str(container["path"]))
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    assert outputs
    # The links too (local variables, see above).
    outputs += [v.name for v in md.modelVariables if v.causality == "local"]
    res = simulate_fmu(str(container["path"]), stop_time=STOP, step_size=container["step"],
                       output_interval=container["step"], output=outputs)
    assert res["time"][-1] == pytest.approx(STOP)
    assert len(res) == round(STOP / container["step"]) + 1
    for n in outputs:
        assert np.all(np.isfinite(res[n])), n
    # The gait's shoulder motion reaches the arms. Standing (after the arms caught their load, before the walk)
    # the trunk leans, so the specific force each shoulder sends (acc: gravity folded in, minus |g| along z) has a
    # forward part; each arm, at rest, hangs half of what the gait's plan expects at the shoulders
    # (payload_expected: both arms and the payload) and pushes on the trunk with -m (acc + |g| z). Without the
    # link the arm would see acc = 0 and no forward force. (z within 5 %: the trunk's angular acceleration acts
    # on the arm's forward centre of mass too.)
    gait = dict((n, float(v)) for n, _, v in container["starts"]["gait"])
    m = gait["payload_expected"] / 2
    standing = (res["time"] > 0.1) & (res["time"] < gait["T_stand"])
    checked = 0
    for arm in ("left", "right"):
        for axis, g, rtol in (("x", 0.0, 0.03), ("z", 9.81, 0.05)):
            acc = next(f"gait.{pa}" for a, pa, b, pb in container["connections"]
                       if b == arm and pb.endswith(f"acc.{axis}"))
            force = next(f"{arm}.{pa}" for a, pa, b, _ in container["connections"]
                         if a == arm and pa.endswith(f"force.{axis}"))
            assert np.abs(res[acc][standing]).max() > 1.0 or axis == "z", (acc, "the trunk does not lean")
            np.testing.assert_allclose(res[force][standing], -m * (g + res[acc][standing]), rtol=rtol,
                                       err_msg=f"{force} against {acc}")
            checked += 1
    assert checked == 4
