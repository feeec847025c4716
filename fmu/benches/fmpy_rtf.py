"""Real-time factor of a 10 s FMPy simulation (1 ms communication step, every output recorded) of each packaged
FMU, against a floor: a minimal C FMU with the same outputs (same names, types and FMI 3 array shapes, values
set by a trivial doStep), compiled with cc and the FMI headers FMPy ships. Prints, for FMI 2 and FMI 3 and both
FMUs, the median real-time factor of the floor and of ours and the median of the paired ratios ours / floor.

The floor and ours run interleaved (floor, ours, floor, ours, ...) so that a loaded machine slows both alike.
Both are extracted once and simulated from their directories, so the time is FMPy's loop (reading the model
description, instantiation, initialisation, the steps and the recording), not the unzipping of the binary.

Usage: .venv/bin/python fmu/benches/fmpy_rtf.py [BIN] [--runs N]   (BIN: target/release/biped-cosim; N: 5)
"""
import argparse
import inspect
import os
import statistics
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import fmpy
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

STOP = 10.0
STEP = 1e-3
HEADERS = Path(fmpy.__file__).parent / "c-code"

# The functions the floor implements; every other function FMPy binds is a stub returning Error.
FLOOR_FMI2 = r"""
#include <stdlib.h>
#include "fmi2Functions.h"
#include "floor_vars.h"

typedef struct { double t; double real[N_REAL + 1]; int ints[N_INT + 1]; int bools[N_BOOL + 1]; } Floor;

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) { return fmi2OK; }
fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions* f, fmi2Boolean visible, fmi2Boolean logging) {
    return calloc(1, sizeof(Floor));
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real t0, fmi2Boolean sd,
                               fmi2Real t1) { ((Floor*)c)->t = t0; return fmi2OK; }
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { return fmi2OK; }
#define GET(NAME, T, FIELD, COUNT, KIND)                                                             \
fmi2Status NAME(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, T value[]) {            \
    Floor* f = c;                                                                                      \
    for (size_t k = 0; k < nvr; k++) {                                                                 \
        if (vr[k] >= N_VR || VR_KIND[vr[k]] != KIND) return fmi2Error;                                  \
        value[k] = f->FIELD[VR_INDEX[vr[k]]];                                                          \
    }                                                                                                  \
    return fmi2OK;                                                                                     \
}
GET(fmi2GetReal, fmi2Real, real, N_REAL, 0)
GET(fmi2GetInteger, fmi2Integer, ints, N_INT, 1)
GET(fmi2GetBoolean, fmi2Boolean, bools, N_BOOL, 2)
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean nos) {
    Floor* f = c;
    f->t = t + h;
    f->real[0] = f->t;
    for (int k = 1; k <= N_REAL; k++) f->real[k] = f->t * k;
    for (int k = 1; k <= N_INT; k++) f->ints[k] = k;
    for (int k = 1; k <= N_BOOL; k++) f->bools[k] = 1;
    return fmi2OK;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
    *value = fmi2False;
    return fmi2OK;
}
"""

FLOOR_FMI3 = r"""
#include <stdlib.h>
#include "fmi3Functions.h"
#include "floor_vars.h"

typedef struct { double t; double real[N_REAL + 1]; int ints[N_INT + 1]; bool bools[N_BOOL + 1]; } Floor;

const char* fmi3GetVersion(void) { return fmi3Version; }
fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean on, size_t n, const fmi3String cat[]) { return fmi3OK; }
fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String res, fmi3Boolean visible,
    fmi3Boolean logging, fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
    const fmi3ValueReference required[], size_t nRequired, fmi3InstanceEnvironment env,
    fmi3LogMessageCallback log, fmi3IntermediateUpdateCallback update) {
    return calloc(1, sizeof(Floor));
}
void fmi3FreeInstance(fmi3Instance c) { free(c); }
fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean td, fmi3Float64 tol, fmi3Float64 t0,
                                       fmi3Boolean sd, fmi3Float64 t1) { ((Floor*)c)->t = t0; return fmi3OK; }
fmi3Status fmi3ExitInitializationMode(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3Terminate(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3Reset(fmi3Instance c) { return fmi3OK; }
/* An array's value reference yields its VR_LEN values. */
#define GET(NAME, T, FIELD, KIND)                                                                      \
fmi3Status NAME(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, T values[], size_t nValues) { \
    Floor* f = c;                                                                                      \
    size_t j = 0;                                                                                      \
    for (size_t k = 0; k < nvr; k++) {                                                                 \
        if (vr[k] >= N_VR || VR_KIND[vr[k]] != KIND) return fmi3Error;                                  \
        for (int e = 0; e < VR_LEN[vr[k]]; e++) {                                                      \
            if (j >= nValues) return fmi3Error;                                                        \
            values[j++] = f->FIELD[VR_INDEX[vr[k]] + e];                                               \
        }                                                                                              \
    }                                                                                                  \
    return j == nValues ? fmi3OK : fmi3Error;                                                          \
}
GET(fmi3GetFloat64, fmi3Float64, real, 0)
GET(fmi3GetInt32, fmi3Int32, ints, 1)
GET(fmi3GetBoolean, fmi3Boolean, bools, 2)
fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 t, fmi3Float64 h, fmi3Boolean nos, fmi3Boolean* event,
                      fmi3Boolean* terminate, fmi3Boolean* early, fmi3Float64* last) {
    Floor* f = c;
    f->t = t + h;
    f->real[0] = f->t;
    for (int k = 1; k <= N_REAL; k++) f->real[k] = f->t * k;
    for (int k = 1; k <= N_INT; k++) f->ints[k] = k;
    for (int k = 1; k <= N_BOOL; k++) f->bools[k] = true;
    *event = false; *terminate = false; *early = false; *last = f->t;
    return fmi3OK;
}
"""

KINDS = {"Real": 0, "Float64": 0, "Integer": 1, "Int32": 1, "Boolean": 2}
FMI2_TYPE = {0: "Real", 1: "Integer", 2: "Boolean"}
FMI3_TYPE = {0: "Float64", 1: "Int32", 2: "Boolean"}


def output_layout(md):
    """(name, kind, length) of every output of `md`, in order (FMI 3 arrays with their length)."""
    out = []
    for v in md.modelVariables:
        if v.causality != "output":
            continue
        n = 1
        for d in getattr(v, "dimensions", None) or []:
            n *= int(d.start)
        out.append((v.name, KINDS[v.type], n))
    return out


def floor_fmu(d, version, layout):
    """Builds the floor FMU with `layout`'s outputs in directory `d`; returns the extracted directory."""
    root = Path(d) / f"Floor_{version}"
    (root / "src").mkdir(parents=True)
    # vr 0 is time; then one value reference per output, each kind numbered from 1 (0: time's slot)
    kinds, index, lens = [0], [0], [1]
    nxt = {0: 1, 1: 1, 2: 1}
    for _, k, n in layout:
        kinds.append(k)
        index.append(nxt[k])
        lens.append(n)
        nxt[k] += n
    header = (
        f"#define N_VR {len(kinds)}\n#define N_REAL {nxt[0] - 1}\n#define N_INT {nxt[1] - 1}\n"
        f"#define N_BOOL {nxt[2] - 1}\n"
        f"static const int VR_KIND[] = {{{', '.join(map(str, kinds))}}};\n"
        f"static const int VR_INDEX[] = {{{', '.join(map(str, index))}}};\n"
        f"static const int VR_LEN[] = {{{', '.join(map(str, lens))}}};\n"
    )
    (root / "src" / "floor_vars.h").write_text(header)
    src = FLOOR_FMI2 if version == "fmi2" else FLOOR_FMI3
    (root / "src" / "floor.c").write_text(src)
    # every other function FMPy binds: a stub returning Error (never called in a simulation)
    cls, prefix = (FMU2Slave, "fmi2") if version == "fmi2" else (FMU3Slave, "fmi3")
    implemented = set(re_functions(src))
    names = sorted({n for n, _ in inspect.getmembers(cls) if n.startswith(prefix)} - implemented)
    (root / "src" / "stubs.c").write_text("".join(f"int {n}(void) {{ return 3; }}\n" for n in names))
    plat = "linux64" if version == "fmi2" else "x86_64-linux"
    (root / "binaries" / plat).mkdir(parents=True)
    subprocess.run(
        ["cc", "-O2", "-shared", "-fPIC", f"-I{HEADERS}", "-o", str(root / "binaries" / plat / "Floor.so"),
         str(root / "src" / "floor.c"), str(root / "src" / "stubs.c")],
        check=True,
    )
    if version == "fmi2":
        vars_ = ['<ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous">'
                 "<Real/></ScalarVariable>"]
        for vr, (name, k, _) in enumerate(layout, start=1):
            vars_.append(f'<ScalarVariable name="{name}" valueReference="{vr}" causality="output" '
                         f'variability="{"continuous" if k == 0 else "discrete"}" initial="exact">'
                         f'<{FMI2_TYPE[k]} start="0"/></ScalarVariable>')
        outs = "".join(f'<Unknown index="{i}"/>' for i in range(2, len(layout) + 2))
        xml = ('<?xml version="1.0" encoding="UTF-8"?>\n<fmiModelDescription fmiVersion="2.0" modelName="Floor" '
               'guid="{floor}" variableNamingConvention="structured"><CoSimulation modelIdentifier="Floor" '
               'canHandleVariableCommunicationStepSize="true"/><ModelVariables>' + "".join(vars_) +
               f"</ModelVariables><ModelStructure><Outputs>{outs}</Outputs></ModelStructure></fmiModelDescription>\n")
    else:
        vars_ = ['<Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>']
        for vr, (name, k, n) in enumerate(layout, start=1):
            var = "continuous" if k == 0 else "discrete"
            start = " ".join(["0" if k != 2 else "false"] * n)
            dim = f'<Dimension start="{n}"/>' if n > 1 else ""
            vars_.append(f'<{FMI3_TYPE[k]} name="{name}" valueReference="{vr}" causality="output" '
                         f'variability="{var}" initial="exact" start="{start}">{dim}</{FMI3_TYPE[k]}>')
        outs = "".join(f'<Output valueReference="{vr}"/>' for vr in range(1, len(layout) + 1))
        xml = ('<?xml version="1.0" encoding="UTF-8"?>\n<fmiModelDescription fmiVersion="3.0" modelName="Floor" '
               'instantiationToken="{floor}" variableNamingConvention="structured"><CoSimulation '
               'modelIdentifier="Floor" canHandleVariableCommunicationStepSize="true"/><ModelVariables>' +
               "".join(vars_) + f"</ModelVariables><ModelStructure>{outs}</ModelStructure></fmiModelDescription>\n")
    (root / "modelDescription.xml").write_text(xml)
    return root


def re_functions(src):
    import re

    return re.findall(r"\b(fmi[23][A-Za-z0-9]+)\s*[(,]", src)


def rtf(path, outs, starts):
    """Real-time factor of one simulate_fmu call (which reads and validates the model description itself)."""
    t0 = time.perf_counter()
    fmpy.simulate_fmu(str(path), stop_time=STOP, output_interval=STEP, output=outs, start_values=starts)
    return STOP / (time.perf_counter() - t0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bin", nargs="?", default="target/release/biped-cosim")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--only", default=None, help="e.g. fmi3/KubirArm")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([a.bin, "fmu", "--out", d], check=True, capture_output=True)
        print(f"{STOP:g} s at {STEP * 1e3:g} ms, every output recorded; medians of {a.runs} interleaved runs "
              f"(floor, ours, floor, ours ...); {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}")
        print(f"{'FMU':20} {'values':>6} {'floor RTF':>10} {'ours RTF':>9} {'ratio':>6}")
        for v in ["fmi2", "fmi3"]:
            for m in ["BipedGait", "KubirArm"]:
                if a.only and a.only != f"{v}/{m}":
                    continue
                ours = Path(d) / "x" / v / m
                with zipfile.ZipFile(f"{d}/{v}/{m}.fmu") as z:
                    z.extractall(ours)
                md = read_model_description(str(ours))
                layout = output_layout(md)
                floor = floor_fmu(Path(d) / "floor" / v / m, v, layout)
                outs = [x.name for x in md.modelVariables if x.causality == "output"]
                starts = {"continuous": True} if m == "BipedGait" else {}
                floors, oursv, ratios = [], [], []
                for _ in range(a.runs):
                    f = rtf(floor, outs, {})
                    o = rtf(ours, outs, starts)
                    floors.append(f)
                    oursv.append(o)
                    ratios.append(o / f)
                n_values = sum(n for _, _, n in layout)
                print(f"{v + ' ' + m:20} {n_values:6d} {statistics.median(floors):10.1f} "
                      f"{statistics.median(oursv):9.1f} {statistics.median(ratios):6.2f}")
                sys.stdout.flush()


if __name__ == "__main__":
    main()
