#!/usr/bin/env python3
"""Benchmark of the fea crate's solvers against CHOLMOD and CalculiX on clamped tet10 tube cantilevers.

For each mesh (built by `cargo run --release -p fea --example scaling`, which also writes the identical
CalculiX deck and the assembled system as Matrix Market), one process per run so that the peak memory
(VmHWM / GNU time %M) belongs to that run:

  ours, AMG-CG   smoothed-aggregation multigrid CG (solver.kind = "cg"), assembly + solve
  ours, direct   faer supernodal Cholesky, assembly + solve
  CHOLMOD        scikit-sparse on the exported matrix (factor + solve only; reading the file not timed)
  CalculiX       ccx (SPOOLES, 2 threads) on the exported deck, whole process wall time

Runs are interleaved (ours, peer, ours, peer, ...) and nice'd, and the median of --repeats runs is printed;
the machine may be shared, so the ratios taken in the same round are the ones to read. It prints every
ratio, the mean tip deflection of each code (the accuracy check), and the multigrid iteration counts with
their growth from the smallest to the largest mesh (target: at most 1.5x from 90k to 225k nodes).

Needs: ccx on PATH (scripts/setup.sh), GNU time (/usr/bin/time), scipy and scikit-sparse
(`pip install scikit-sparse`, which needs libsuitesparse-dev).
"""
import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# Tube 0.8 m x d 60 mm x 6 mm wall; divisions (axial, circumferential, wall) giving 90,300, 154,350 and
# 225,200 nodes.
DEFAULT_MESHES = ["tube-tet10:150x30x2", "tube-tet10:220x35x2", "tube-tet10:281x40x2"]


def cholmod_child(mtx: str) -> None:
    """Runs in a child process: factor + solve with CHOLMOD, prints 'seconds,peak_mib,tip_uy,residual'."""
    import numpy as np
    import scipy.io
    from sksparse.cholmod import cholesky

    k = scipy.io.mmread(mtx).tocsc()
    b = np.asarray(scipy.io.mmread(mtx + ".rhs.mtx")).ravel()
    tip = np.loadtxt(mtx + ".tip.txt", dtype=np.int64, ndmin=1)
    t0 = time.perf_counter()
    x = cholesky(k)(b)
    t = time.perf_counter() - t0
    res = np.linalg.norm(k @ x - b) / np.linalg.norm(b)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"{t:.3f},{peak:.0f},{x[tip].mean():.9e},{res:.2e}")


def run(cmd, cwd=None, env=None):
    """Runs cmd under nice and GNU time; returns (stdout, wall_s, peak_mib)."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as tf:
        full = ["nice", "-n", "5", "/usr/bin/time", "-f", "%e %M", "-o", tf.name] + cmd
        p = subprocess.run(full, cwd=cwd, capture_output=True, text=True,
                           env=None if env is None else {**os.environ, **env})
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr[-2000:]}")
        wall, kb = tf.read().split()[-2:]
    return p.stdout, float(wall), float(kb) / 1024.0


def ours(binary, mesh, divs, solver, inp=None, mtx=None):
    args = [str(binary), mesh, *divs.split("x"), solver]
    if inp or mtx:
        args += [inp or "", mtx or ""]
    out, _, _ = run(args)
    f = out.strip().splitlines()[-1].split(",")
    return {
        "nodes": int(f[1]),
        "eq": int(f[2]),
        "wall": float(f[5]) + float(f[6]),
        "mib": float(f[7]),
        "tip": float(f[8]),
        "iters": int(f[9]) if len(f) > 9 and f[9] else None,
        "setup": float(f[10]) if len(f) > 10 and f[10] else None,
        "assembly": float(f[5]),
    }


def calculix(workdir):
    # Both cores for SPOOLES, as ours and CHOLMOD use.
    threads = {"OMP_NUM_THREADS": "2", "CCX_NPROC_EQUATION_SOLVER": "2"}
    _, wall, mib = run(["ccx", "bar"], cwd=workdir, env=threads)
    s, n, on = 0.0, 0, False
    for line in (Path(workdir) / "bar.dat").read_text().splitlines():
        if "displacements" in line:
            on = "N_TIP " in line
        elif on and len(line.split()) == 4:
            s += float(line.split()[2])
            n += 1
    return {"wall": wall, "mib": mib, "tip": s / max(n, 1)}


def cholmod(mtx):
    out, _, mib = run([sys.executable, __file__, "--cholmod-child", mtx])
    t, peak, tip, res = out.strip().splitlines()[-1].split(",")
    return {"wall": float(t), "mib": float(peak), "tip": float(tip), "res": res}


def med(runs, key):
    return statistics.median(r[key] for r in runs)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("meshes", nargs="*", default=DEFAULT_MESHES,
                    help="MESH:NXxNYxNZ as for the scaling example (default: %(default)s)")
    ap.add_argument("--repeats", type=int, default=1, help="runs per code and mesh (median printed)")
    ap.add_argument("--no-ccx", action="store_true", help="skip CalculiX")
    ap.add_argument("--no-cholmod", action="store_true", help="skip CHOLMOD")
    ap.add_argument("--no-direct", action="store_true", help="skip our direct solver")
    ap.add_argument("--cholmod-child", metavar="MTX", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.cholmod_child:
        cholmod_child(a.cholmod_child)
        return
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    subprocess.run(["nice", "-n", "5", "cargo", "build", "--release", "-q", "-p", "fea", "--example", "scaling"],
                   cwd=ROOT, check=True)
    binary = target / "release" / "examples" / "scaling"
    iters = []
    for spec in a.meshes:
        mesh, divs = spec.split(":")
        load0 = os.getloadavg()
        with tempfile.TemporaryDirectory() as w:
            inp, mtx = os.path.join(w, "bar.inp"), os.path.join(w, "k.mtx")
            runs = {"amg": [], "direct": [], "cholmod": [], "ccx": []}
            for r in range(a.repeats):
                # The first AMG run also writes the CalculiX deck and the matrix (outside its timed part).
                runs["amg"].append(ours(binary, mesh, divs, "cg", inp, mtx) if r == 0
                                   else ours(binary, mesh, divs, "cg"))
                if not a.no_ccx:
                    runs["ccx"].append(calculix(w))
                if not a.no_direct:
                    runs["direct"].append(ours(binary, mesh, divs, "direct"))
                if not a.no_cholmod:
                    runs["cholmod"].append(cholmod(mtx))
            amg = runs["amg"][0]
            load1 = os.getloadavg()
            print(f"\n{spec}: {amg['nodes']} nodes, {amg['eq']} equations, {a.repeats} run(s) each, nice -n 5; "
                  f"load average (1 min) {load0[0]:.2f} before, {load1[0]:.2f} after")
            print(f"  {'code':<14}{'wall s':>9}{'peak MiB':>10}{'tip uy (m)':>17}{'rel. to AMG':>13}")
            tip0 = amg["tip"]
            for name, key in [("ours AMG-CG", "amg"), ("ours direct", "direct"), ("CHOLMOD", "cholmod"),
                              ("CalculiX", "ccx")]:
                if runs[key]:
                    extra = f"  residual {runs[key][0]['res']}" if key == "cholmod" else ""
                    print(f"  {name:<14}{med(runs[key], 'wall'):>9.2f}{med(runs[key], 'mib'):>10.0f}"
                          f"{runs[key][0]['tip']:>17.9e}{runs[key][0]['tip'] / tip0 - 1:>+13.2e}{extra}")
            names = [k for k in ("amg", "direct", "cholmod", "ccx") if runs[k]]
            for i, x in enumerate(names):
                for y in names[i + 1:]:
                    print(f"  ratio wall {x}/{y} = {med(runs[x], 'wall') / med(runs[y], 'wall'):.3f}, "
                          f"memory {med(runs[x], 'mib') / med(runs[y], 'mib'):.3f}")
            print(f"  AMG-CG iterations: {[r['iters'] for r in runs['amg']]}; assembly "
                  f"{med(runs['amg'], 'assembly'):.2f} s, multigrid set-up {med(runs['amg'], 'setup'):.2f} s, "
                  f"CG {med(runs['amg'], 'wall') - med(runs['amg'], 'assembly') - med(runs['amg'], 'setup'):.2f} s")
            iters.append((amg["nodes"], amg["iters"]))
    if len(iters) > 1:
        (n0, i0), (n1, i1) = iters[0], iters[-1]
        print(f"\nmultigrid iterations {i0} at {n0} nodes -> {i1} at {n1} nodes: growth {i1 / i0:.2f}x (target <= 1.5x)")


if __name__ == "__main__":
    main()
