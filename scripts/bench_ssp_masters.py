#!/usr/bin/env python3
"""Wall time of the walking system in each master: median of N runs of scripts/cosim_system.py (each run a new
process: load the SSP, instantiate three FMUs, step to the DefaultExperiment's stop time, record every output).

    .venv/bin/python scripts/bench_ssp_masters.py SSP_DIR [N]

SSP_DIR holds CarryPayload.ssp and CarryPayload_fmi3.ssp (`biped-cosim ssp --out SSP_DIR`). Prints the median
and the spread per case and the ratios to ecospy/FMI 2.
"""
import argparse
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

here = pathlib.Path(__file__).resolve().parent
ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                             formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("ssp_dir", nargs="?", default="out/ssp", type=pathlib.Path,
                help="directory with CarryPayload.ssp and CarryPayload_fmi3.ssp (default: out/ssp)")
ap.add_argument("n", nargs="?", default=5, type=int, help="runs per case (default: 5)")
args = ap.parse_args()
ssp_dir, n = args.ssp_dir, args.n
if n < 1:
    ap.error(f"n = {n}: give at least 1 run per case")
cases = [("ecospy", "CarryPayload.ssp"), ("libcosim", "CarryPayload.ssp"), ("ecospy", "CarryPayload_fmi3.ssp")]
for _, ssp in cases:
    if not (ssp_dir / ssp).is_file():
        ap.error(f"{ssp_dir / ssp} not found: write it with `target/release/biped-cosim ssp --out {ssp_dir}`")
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
