"""Time of BipedGait's ExitInitializationMode through FMPy (the walk planned and solved for the default
parameters: 4 steps from standing to standing), FMI 2 and FMI 3, for one or more sets of packaged FMUs run
interleaved in one process (A2, A3, B2, B3, A2, ...), so that a loaded machine slows all of them alike.

Each call: instantiate, enter initialisation mode, then `exitInitializationMode()` timed by the wall clock and
by the calling thread's CPU time (on a loaded machine the wall time also holds the time the thread waited for a
core; the walk solve runs its parts on both cores, the calling thread computing one of them, so its CPU time is
only that part's: read the wall time), terminate, free. One warm-up call per FMU first. Prints the medians.

Usage: .venv/bin/python fmu/benches/fmpy_exit_init.py DIR [DIR ...] [--runs N] [--reverse]
       (DIR/fmi2/BipedGait.fmu and DIR/fmi3/BipedGait.fmu, as `biped-cosim fmu --out DIR --model BipedGait` writes;
       N: 15; --reverse: FMI 3 before FMI 2 in each round)
"""
import argparse
import statistics
import tempfile
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave


def exit_init(version, md, unzipdir):
    """Wall and thread-CPU seconds of one exitInitializationMode()."""
    cls = FMU2Slave if version == 2 else FMU3Slave
    f = cls(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName="exit_init")
    f.instantiate()
    if version == 2:
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
    else:
        f.enterInitializationMode(startTime=0.0)
    c0, t0 = time.thread_time(), time.perf_counter()
    f.exitInitializationMode()
    t1, c1 = time.perf_counter(), time.thread_time()
    f.terminate()
    f.freeInstance()
    return t1 - t0, c1 - c0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--runs", type=int, default=15)
    ap.add_argument("--reverse", action="store_true")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        sets = []
        for d in a.dirs:
            for v in ((3, 2) if a.reverse else (2, 3)):
                fmu = f"{d}/fmi{v}/BipedGait.fmu"
                ud = extract(fmu, unzipdir=f"{tmp}/{len(sets)}")
                sets.append((d, v, read_model_description(fmu), ud))
        run(sets, a)


def run(sets, a):
    for _, v, md, ud in sets:
        exit_init(v, md, ud)
    times = {(d, v): [] for d, v, _, _ in sets}
    for _ in range(a.runs):
        for d, v, md, ud in sets:
            times[(d, v)].append(exit_init(v, md, ud))
    for (d, v), ts in times.items():
        wall = statistics.median(w for w, _ in ts)
        cpu = statistics.median(c for _, c in ts)
        print(f"{d} FMI {v}: ExitInitializationMode median {1e3 * wall:.1f} ms wall, {1e3 * cpu:.1f} ms thread CPU "
              f"({a.runs} calls)")


if __name__ == "__main__":
    main()
