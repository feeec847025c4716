"""Real-time factor of a 10 s FMPy simulation of each packaged FMU (1 ms communication step, all outputs
recorded). Usage: .venv/bin/python fmu/benches/fmpy_rtf.py [BIN]   (BIN: target/release/biped-cosim)."""
import subprocess
import sys
import tempfile
import time

import fmpy
from fmpy import read_model_description

bin_ = sys.argv[1] if len(sys.argv) > 1 else "target/release/biped-cosim"
with tempfile.TemporaryDirectory() as d:
    subprocess.run([bin_, "fmu", "--out", d], check=True, capture_output=True)
    for v in ["fmi2", "fmi3"]:
        for m in ["BipedGait", "KubirArm"]:
            path = f"{d}/{v}/{m}.fmu"
            md = read_model_description(path)
            outs = [x.name for x in md.modelVariables if x.causality == "output"]
            starts = {"continuous": True} if m == "BipedGait" else {}
            best = None
            for _ in range(3):
                t0 = time.perf_counter()
                fmpy.simulate_fmu(path, stop_time=10.0, output_interval=1e-3, output=outs, start_values=starts)
                wall = time.perf_counter() - t0
                best = wall if best is None else min(best, wall)
            print(f"{v} {m}: 10 s simulated in {best:.3f} s wall, real-time factor {10.0 / best:.1f} "
                  f"({len(outs)} outputs recorded)")
