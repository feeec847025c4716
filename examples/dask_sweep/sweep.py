#!/usr/bin/env python3
"""Design sweep of the biped carrying a payload on Dask: payload x step length x trunk parameters, every case an
independent FMPy simulation of the packaged FMI 2 FMUs, on a `dask.distributed.LocalCluster` by default or on a
real cluster by `--scheduler ADDRESS`.

One case (both FMUs FMI 2, 1 ms communication interval):
  1. The trunk parameters are robot data, not FMU parameters: the case extracts BipedGait.fmu into a temporary
     directory, writes `[trunk] mass` and `[trunk] com_distance` into its `resources/BipedGait.toml` (tomlkit,
     comments kept) and simulates the extracted directory.
  2. The load the gait plans for: a KubirArm holding the ch. 5 load-test pose with half the payload comes to
     rest; its shoulder wrench gives the weight of arm + half payload (`payload_expected` = twice that mass) and
     where it acts (`payload_offset`).
  3. BipedGait walks `n_steps` steps of `S_x` = the step length (the other walking parameters at their
     defaults: seed 000 experiment 1). Its planned motion does not depend on its wrench inputs (the walk is
     solved once, at initialisation, for the expected load), so two KubirArm instances (left, right), started
     at rest in their drooped pose of step 2, are driven by its shoulder motion (`shoulder_L/R.acc|omega|alpha`
     -> `base.acc|omega|alpha`) first; then BipedGait, which has no state, evaluates the same walk with the
     arms' shoulder wrenches as its `wrench_L/R` inputs. That is the two-way coupling a master would compute
     (both FMUs see the other's outputs linearly interpolated between the 1 ms samples).
  4. The row: peak |leg joint torque| (N.m) and which joint, min ZMP stability margin (m, negative: the ZMP
     left the support polygon), peak arm motor torque over rating (-) and which arm/joint, the planned load,
     wall time.

The FMU files are read once by the client and scattered to every worker (so a real cluster needs no shared
file system); the results come back as rows, in case order, to a CSV written atomically (temporary file +
rename). A case that fails (an unreachable step length, say) becomes a row with `status` = the FMU's message,
not a failed sweep.

    python examples/dask_sweep/sweep.py --fmus fmus/fmi2 --payload 0,5,10 --step-length 0.3,0.4 \
        --trunk-mass 30.8,36 --trunk-com 0.40,0.45 --out sweep.csv                   # LocalCluster, 2 workers
    python examples/dask_sweep/sweep.py ... --scheduler tcp://scheduler.example:8786             # an existing cluster
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import itertools
import math
import os
import pathlib
import sys
import tempfile
import time

import numpy as np

LEG_JOINTS = [f"{s}{i}" for s in "LR" for i in range(1, 7)]
ARM_INPUTS = [f"base.{q}.{a}" for q in ("acc", "omega", "alpha") for a in "xyz"]
ARM_RATIOS = [f"torque_ratio[{i}]" for i in range(1, 6)]
ARM_Q = [f"q[{i}]" for i in range(1, 6)]
#: Standard gravity (m/s2), as in both FMUs' robot data.
G = 9.80665
#: Time the arm is given to come to rest before its shoulder wrench is read (s); it settles in < 1 s.
ARM_SETTLE_S = 1.5

#: CSV columns: the case, then the results (units in the names), then bookkeeping.
CASE_COLUMNS = ["case", "payload_kg", "step_length_m", "trunk_mass_kg", "trunk_com_distance_m"]
RESULT_COLUMNS = ["planned_load_kg", "peak_leg_torque_Nm", "peak_leg_torque_joint", "min_zmp_margin_m",
                  "peak_arm_torque_ratio", "peak_arm_torque_ratio_joint", "status"]
COLUMNS = CASE_COLUMNS + RESULT_COLUMNS + ["wall_time_s"]


@dataclasses.dataclass(frozen=True)
class Case:
    """One point of the design sweep (SI units)."""
    case: int
    payload_kg: float
    step_length_m: float
    trunk_mass_kg: float
    trunk_com_distance_m: float


@dataclasses.dataclass(frozen=True)
class Options:
    """How every case is simulated."""
    n_steps: int = 2
    #: Communication interval of both FMUs (s).
    interval: float = 1e-3
    #: Stop time (s); None: BipedGait's default experiment.
    stop_time: float | None = None


def grid(payloads, step_lengths, trunk_masses, trunk_coms) -> list[Case]:
    """The full factorial design, numbered from 0."""
    return [Case(i, *map(float, p)) for i, p in
            enumerate(itertools.product(payloads, step_lengths, trunk_masses, trunk_coms))]


def edit_trunk(toml_path: pathlib.Path, mass: float, com_distance: float) -> None:
    """Sets `[trunk] mass` (kg) and `[trunk] com_distance` (m) in a BipedGait.toml, keeping everything else."""
    import tomlkit

    doc = tomlkit.parse(toml_path.read_text())
    trunk = doc.get("trunk")
    if trunk is None or "mass" not in trunk or "com_distance" not in trunk:
        raise ValueError(f"resources/{toml_path.name}: no [trunk] table with `mass` and `com_distance` (the robot-data format of "
                         f"data/biped.toml is expected)")
    for key, value in (("mass", mass), ("com_distance", com_distance)):
        if not (isinstance(value, float) and math.isfinite(value) and value > 0):
            raise ValueError(f"trunk {key} = {value!r}: must be a finite number > 0")
        trunk[key] = value
    tmp = toml_path.with_suffix(".toml.tmp")
    tmp.write_text(tomlkit.dumps(doc))
    os.replace(tmp, toml_path)


class _Log:
    """FMPy logger callback: keeps the FMU's messages for the error of a failed case."""

    def __init__(self):
        self.messages = []

    def __call__(self, _env, _instance, status, category, message):
        if status >= 2:  # Discard, Error, Fatal
            self.messages.append(f"[{category.decode(errors='replace')}] {message.decode(errors='replace')}")


def _simulate(path, log: _Log, **kw):
    """FMPy's simulate_fmu with `log` as the FMU's logger. Caution (FMPy's behaviour, not the FMUs'): FMPy's native
    logger proxy keeps the last custom logger in a process-wide variable, so once this has returned, an FMU that
    later logs through FMPy's default callbacks in the same process calls a freed callback and crashes it. Run
    sweeps in processes of their own (Dask workers are), or always pass a logger."""
    from fmpy import simulate_fmu

    try:
        return simulate_fmu(str(path), logger=log, **kw)
    except Exception as e:  # FMPy raises a bare Exception with the status; the reason is in the log
        detail = "; ".join(log.messages) or str(e)
        raise RuntimeError(detail) from e


def run_case(case: Case, biped_fmu: bytes, arm_fmu: bytes, opts: Options = Options()) -> dict:
    """Simulates one case from the bytes of BipedGait.fmu and KubirArm.fmu (FMI 2); returns its CSV row."""
    from fmpy import extract, read_model_description

    t0 = time.perf_counter()
    row = {k: getattr(case, k) for k in CASE_COLUMNS}
    try:
        with tempfile.TemporaryDirectory(prefix="biped-cosim-sweep-") as tmp:
            tmp = pathlib.Path(tmp)
            (tmp / "BipedGait.fmu").write_bytes(biped_fmu)
            (tmp / "KubirArm.fmu").write_bytes(arm_fmu)
            biped = pathlib.Path(extract(tmp / "BipedGait.fmu", tmp / "biped"))
            arm = pathlib.Path(extract(tmp / "KubirArm.fmu", tmp / "arm"))
            edit_trunk(biped / "resources" / "BipedGait.toml", case.trunk_mass_kg, case.trunk_com_distance_m)
            shoulder = {s: [f"shoulder_{s}.{q}.{a}" for q in ("acc", "omega", "alpha") for a in "xyz"]
                        for s in "LR"}
            wrench = {s: [f"wrench_{s}.{q}.{a}" for q in ("force", "moment") for a in "xyz"] for s in "LR"}
            arm_wrench = [f"shoulder.{q}.{a}" for q in ("force", "moment") for a in "xyz"]
            held = {v.name: float(v.start) for v in read_model_description(str(arm)).modelVariables
                    if v.causality == "input" and v.name.startswith("q_set[")}
            arm_inputs = ARM_INPUTS + sorted(held) + ["payload.mass"]

            def drive_arm(time_s, motion, q0=None):
                """KubirArm holding the load-test pose with half the payload, its base moving as `motion`
                (columns of ARM_INPUTS, or None: at rest), starting at rest at joint angles `q0` (None: the pose
                itself). Every input gets a signal (FMPy warns otherwise)."""
                sig = np.zeros(len(time_s), dtype=[("time", float)] + [(n, float) for n in arm_inputs])
                sig["time"] = time_s
                for n in ARM_INPUTS:
                    sig[n] = 0.0 if motion is None else motion[n]
                for n, v in held.items():
                    sig[n] = v
                sig["payload.mass"] = case.payload_kg / 2
                start = {"payload.mass": case.payload_kg / 2}
                start.update({f"q0[{i + 1}]": q for i, q in enumerate(q0 or [])})
                return _simulate(arm, _Log(), stop_time=float(time_s[-1]), output_interval=opts.interval,
                                 start_values=start, input=sig, output=ARM_RATIOS + arm_wrench + ARM_Q)

            # 1. The load the gait plans for: one arm at rest with half the payload; its settled shoulder wrench
            #    is the weight W of arm + payload acting at r = (-M_y/F_z, M_x/F_z) from the shoulder. Its
            #    settled (drooped) joint angles are where the walking arms start, at rest: no start-up transient.
            rest = drive_arm(np.array([0.0, ARM_SETTLE_S]), None)
            q_rest = [float(rest[n][-1]) for n in ARM_Q]
            f_z, m_x, m_y = (float(rest[n][-1]) for n in ("shoulder.force.z", "shoulder.moment.x",
                                                           "shoulder.moment.y"))
            plan = {"S_x": case.step_length_m, "n_steps": opts.n_steps,
                    "payload_expected": 2 * -f_z / G, "payload_offset.x": -m_y / f_z,
                    "payload_offset.y": m_x / f_z}
            # 2. The planned motion. It does not depend on the wrench inputs (BipedGait plans the walk once, at
            #    initialisation, for the expected load), so the arms can be driven by it before the gait sees
            #    their reactions ...
            motion = _simulate(biped, _Log(), stop_time=opts.stop_time, output_interval=opts.interval,
                               start_values=plan, output=shoulder["L"] + shoulder["R"])
            best = (-1.0, "")
            reactions = np.zeros(len(motion), dtype=[("time", float)] + [(n, float) for s in "LR"
                                                                          for n in wrench[s]])
            reactions["time"] = motion["time"]
            for side in "LR":
                base = {dst: motion[src] for src, dst in zip(shoulder[side], ARM_INPUTS)}
                res = drive_arm(motion["time"], base, q_rest)
                for name in ARM_RATIOS:
                    peak = float(np.max(res[name]))
                    if peak > best[0]:
                        best = (peak, f"{side}:{name}")
                for src, dst in zip(arm_wrench, wrench[side]):
                    reactions[dst] = res[src]
            row["peak_arm_torque_ratio"], row["peak_arm_torque_ratio_joint"] = best
            # 3. ... and BipedGait, which has no state, then evaluates the same walk with the arms' dynamic
            #    reactions as its wrench inputs: what a master coupling both ways would compute.
            gait = _simulate(biped, _Log(), stop_time=opts.stop_time, output_interval=opts.interval,
                             start_values=plan, input=reactions,
                             output=[f"tau_{j}" for j in LEG_JOINTS] + ["zmp.margin"])
            tau = np.abs(np.stack([gait[f"tau_{j}"] for j in LEG_JOINTS]))
            j_leg, k_leg = np.unravel_index(np.argmax(tau), tau.shape)
            row["peak_leg_torque_Nm"] = float(tau[j_leg, k_leg])
            row["peak_leg_torque_joint"] = LEG_JOINTS[j_leg]
            row["min_zmp_margin_m"] = float(np.min(gait["zmp.margin"]))
            row["planned_load_kg"] = plan["payload_expected"]
            row["status"] = "ok"
    except Exception as e:  # one failing case must not stop the sweep: its row says why
        for k in RESULT_COLUMNS:
            row.setdefault(k, "")
        row["status"] = "error: " + " ".join(str(e).replace(",", ";").split())
    row["wall_time_s"] = round(time.perf_counter() - t0, 3)
    return row


def run_sweep(client, cases: list[Case], biped_fmu: bytes, arm_fmu: bytes, opts: Options = Options(),
              progress=None) -> list[dict]:
    """Runs every case on `client`'s cluster; `progress(done, total, row)` after each. Rows in case order."""
    from distributed import as_completed

    # The workers import this file as the module `sweep` (a real cluster's workers do not have it).
    client.upload_file(str(pathlib.Path(__file__).resolve()))
    biped_f, arm_f = client.scatter([biped_fmu, arm_fmu], broadcast=True)
    futures = [client.submit(run_case, c, biped_f, arm_f, opts, key=f"sweep-case-{c.case}-{id(cases)}",
                             pure=False) for c in cases]
    rows = []
    for fut in as_completed(futures):
        row = fut.result()
        rows.append(row)
        if progress:
            progress(len(rows), len(cases), row)
    return sorted(rows, key=lambda r: r["case"])


def write_csv(path: pathlib.Path, rows: list[dict]) -> None:
    """Writes the table atomically (temporary file in the same directory, then rename)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)


def svg(rows: list[dict]) -> str:
    """Two panels against payload, one line per (step length, trunk mass, trunk CoM): min ZMP margin (mm) and
    peak arm motor-torque ratio. Plain SVG (no plotting dependency); failed cases are left out."""
    ok = [r for r in rows if r["status"] == "ok"]
    groups = {}
    for r in ok:
        groups.setdefault((r["step_length_m"], r["trunk_mass_kg"], r["trunk_com_distance_m"]), []).append(r)
    colors = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442"]
    w, h, ml, mr, mt, mb = 460, 320, 70, 15, 35, 50
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * w}" height="{h + 22 * ((len(groups) + 1) // 2) + 10}" '
           f'font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/>']
    panels = [("min ZMP margin (mm)", lambda r: 1e3 * r["min_zmp_margin_m"], 0.0),
              ("peak arm motor torque / rating (-)", lambda r: r["peak_arm_torque_ratio"], 1.0)]
    xs = [r["payload_kg"] for r in ok] or [0.0, 1.0]
    x0, x1 = min(xs), max(xs) if max(xs) > min(xs) else min(xs) + 1
    for p_i, (label, f, ref) in enumerate(panels):
        ys = [f(r) for r in ok] + [ref]
        y0, y1 = min(ys), max(ys)
        pad = 0.08 * (y1 - y0 or 1.0)
        y0, y1 = y0 - pad, y1 + pad
        ox = p_i * w
        X = lambda x: ox + ml + (x - x0) / (x1 - x0) * (w - ml - mr)
        Y = lambda y: mt + (y1 - y) / (y1 - y0) * (h - mt - mb)
        out.append(f'<text x="{ox + w / 2}" y="20" text-anchor="middle" font-size="13">{label} vs payload</text>')
        out.append(f'<rect x="{ox + ml}" y="{mt}" width="{w - ml - mr}" height="{h - mt - mb}" fill="none" '
                   f'stroke="#444"/>')
        for k in range(5):
            yv = y0 + (y1 - y0) * k / 4
            out.append(f'<text x="{ox + ml - 5}" y="{Y(yv) + 4:.1f}" text-anchor="end">{yv:.3g}</text>')
            xv = x0 + (x1 - x0) * k / 4
            out.append(f'<text x="{X(xv):.1f}" y="{h - mb + 16}" text-anchor="middle">{xv:.3g}</text>')
        out.append(f'<line x1="{X(x0):.1f}" x2="{X(x1):.1f}" y1="{Y(ref):.1f}" y2="{Y(ref):.1f}" stroke="#999" '
                   f'stroke-dasharray="4,3"/>')
        out.append(f'<text x="{ox + w / 2}" y="{h - 12}" text-anchor="middle">payload (kg)</text>')
        for g_i, (key, rs) in enumerate(sorted(groups.items())):
            rs = sorted(rs, key=lambda r: r["payload_kg"])
            c = colors[g_i % len(colors)]
            pts = " ".join(f"{X(r['payload_kg']):.1f},{Y(f(r)):.1f}" for r in rs)
            out.append(f'<polyline points="{pts}" fill="none" stroke="{c}" stroke-width="1.8"/>')
            out += [f'<circle cx="{X(r["payload_kg"]):.1f}" cy="{Y(f(r)):.1f}" r="3" fill="{c}"/>' for r in rs]
    for g_i, key in enumerate(sorted(groups)):
        c = colors[g_i % len(colors)]
        lx, ly = 20 + (g_i % 2) * w, h + 10 + 22 * (g_i // 2)
        out.append(f'<line x1="{lx}" x2="{lx + 25}" y1="{ly}" y2="{ly}" stroke="{c}" stroke-width="2"/>')
        out.append(f'<text x="{lx + 32}" y="{ly + 4}">S_x {key[0]} m, trunk {key[1]} kg, CoM {key[2]} m</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def write_text(path: pathlib.Path, text: str) -> None:
    """Writes `text` atomically (temporary file in the same directory, then rename)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)


def _floats(text: str, what: str) -> list[float]:
    try:
        values = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{what}: {text!r} is not a comma-separated list of numbers")
    if not values or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"{what}: {text!r} needs at least one finite number")
    return values


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--fmus", type=pathlib.Path, default=pathlib.Path("out/fmus/fmi2"),
                   help="directory with the FMI 2 BipedGait.fmu and KubirArm.fmu (`biped-cosim fmu --out D` "
                        "writes D/fmi2/); default out/fmus/fmi2 of scripts/reproduce.sh")
    p.add_argument("--payload", type=lambda s: _floats(s, "--payload"), default=[0.0, 10.0],
                   help="payloads carried by the two arms together, kg (comma-separated)")
    p.add_argument("--step-length", type=lambda s: _floats(s, "--step-length"), default=[0.3, 0.4],
                   help="step lengths S_x, m")
    p.add_argument("--trunk-mass", type=lambda s: _floats(s, "--trunk-mass"), default=[30.8],
                   help="trunk masses, kg ([trunk] mass of BipedGait.toml; Table 3: 30.8)")
    p.add_argument("--trunk-com", type=lambda s: _floats(s, "--trunk-com"), default=[0.45],
                   help="trunk centre-of-mass distances from the waist, m ([trunk] com_distance)")
    p.add_argument("--n-steps", type=int, default=Options.n_steps, help="steps walked per case")
    p.add_argument("--interval", type=float, default=Options.interval, help="communication interval, s")
    p.add_argument("--stop-time", type=float, default=None, help="stop time, s (default: BipedGait's)")
    p.add_argument("--scheduler", default=None,
                   help="address of a running Dask scheduler (tcp://host:8786); default: a LocalCluster")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    p.add_argument("--out", type=pathlib.Path, default=pathlib.Path("sweep.csv"),
                   help="output CSV; the plot goes beside it with the suffix .svg")
    a = p.parse_args(argv)
    if a.n_steps < 1 or a.workers < 1 or not (a.interval > 0):
        p.error(f"--n-steps {a.n_steps} and --workers {a.workers} must be >= 1, --interval {a.interval} > 0")
    fmus = {}
    for name in ("BipedGait", "KubirArm"):
        f = a.fmus / f"{name}.fmu"
        if not f.is_file():
            p.error(f"{f} not found: package the FMUs with `target/release/biped-cosim fmu --out fmus` "
                    f"and pass --fmus fmus/fmi2")
        fmus[name] = f.read_bytes()
    cases = grid(a.payload, a.step_length, a.trunk_mass, a.trunk_com)
    opts = Options(n_steps=a.n_steps, interval=a.interval, stop_time=a.stop_time)

    from distributed import Client, LocalCluster

    t0 = time.perf_counter()
    if a.scheduler:
        client, cluster = Client(a.scheduler), None
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    print(f"sweep: {len(cases)} cases on {len(client.scheduler_info()['workers'])} workers "
          f"({a.scheduler or 'LocalCluster'})", file=sys.stderr)

    def progress(done, total, row):
        print(f"sweep: [{done}/{total}] case {row['case']} ({row['payload_kg']} kg, S_x {row['step_length_m']} m, "
              f"trunk {row['trunk_mass_kg']} kg / {row['trunk_com_distance_m']} m): {row['status']} "
              f"in {row['wall_time_s']} s", file=sys.stderr)

    try:
        rows = run_sweep(client, cases, fmus["BipedGait"], fmus["KubirArm"], opts, progress)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    write_csv(a.out, rows)
    plot = a.out.with_suffix(".svg")
    write_text(plot, svg(rows))
    failed = sum(r["status"] != "ok" for r in rows)
    print(f"sweep: wrote {a.out} ({len(rows)} rows, {failed} failed) and {plot} in {time.perf_counter() - t0:.1f} s",
          file=sys.stderr)
    return 1 if failed == len(rows) else 0


if __name__ == "__main__":
    sys.exit(main())
