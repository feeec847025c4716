#!/usr/bin/env python3
"""Wall time of the walking system in each master: median of N runs of scripts/cosim_system.py (each run a new
process: load the SSP, instantiate three FMUs, step to the DefaultExperiment's stop time, record every output).

    .venv/bin/python scripts/bench_ssp_masters.py SSP_DIR [N]

SSP_DIR holds CarryPayload.ssp and CarryPayload_fmi3.ssp (`biped-cosim ssp --out SSP_DIR`). Prints the median
and the spread per case and the ratios to ecospy/FMI 2.
"""
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

here = pathlib.Path(__file__).resolve().parent
ssp_dir = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/ssp")
n = int(sys.argv[2]) if len(sys.argv) > 2 else 5
cases = [("ecospy", "CarryPayload.ssp"), ("libcosim", "CarryPayload.ssp"), ("ecospy", "CarryPayload_fmi3.ssp")]
res = {}
with tempfile.TemporaryDirectory() as tmp:
    for master, ssp in cases:
        times = []
        for i in range(n):
            t0 = time.perf_counter()
            r = subprocess.run([sys.executable, str(here / "cosim_system.py"), "run", "--master", master, "--ssp",
                                str(ssp_dir / ssp), "--out", f"{tmp}/r.csv"], capture_output=True, text=True)
            times.append(time.perf_counter() - t0)
            if r.returncode != 0:
                sys.exit(f"{master} {ssp} failed:\n{r.stderr}")
            print(f"{master} {ssp} run {i + 1}/{n}: {times[-1]:.2f} s", file=sys.stderr, flush=True)
        res[(master, ssp)] = times
base = statistics.median(res[cases[0]])
print("| master | SSP | median wall (s) | min–max (s) | ratio to ecospy FMI 2 |")
print("|---|---|---|---|---|")
for (master, ssp), t in res.items():
    m = statistics.median(t)
    print(f"| {master} | {ssp} | {m:.2f} | {min(t):.2f}–{max(t):.2f} | {m / base:.2f} |")
