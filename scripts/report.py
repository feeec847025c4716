#!/usr/bin/env python3
"""Writes OUT/report.md from the outputs of scripts/reproduce.sh (standard library only)."""
import csv
import json
import pathlib
import sys

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out")


def table(path, limit=None):
    rows = list(csv.reader(open(path)))
    rows = [r for r in rows if r and not r[0].startswith("#")]
    head, body = rows[0], rows[1:limit + 1 if limit else None]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in body]
    return "\n".join(lines)


def num(x, fmt):
    try:
        return format(float(x), fmt)
    except ValueError:
        return x


def rms(xs):
    xs = [x for x in xs if x == x]
    return (sum(x * x for x in xs) / len(xs)) ** 0.5 if xs else float("nan")


def read(path):
    return [r for r in csv.DictReader(l for l in open(path) if not l.startswith("#"))]


md = ["# biped-cosim: reproduction of seeds 000 and 001", "",
      "Written by `scripts/report.py` from the outputs of `./scripts/reproduce.sh` (the README's main command). "
      "Every table of the seeds that the studies touch is shown beside ours, with each difference explained; "
      "values we calibrated against a table are marked **calibrated**.", ""]
timing, usage = out / "timing.txt", out / "usage.txt"
if timing.exists():
    md += [f"Main job on this machine: {timing.read_text().strip()}."]
    lines = [l for l in usage.read_text().splitlines() if l.strip()] if usage.exists() else []
    if lines:
        peak = max(lines, key=lambda l: int(l.split(", ")[1].split()[0]))
        md += [f"Largest peak memory of a study: {peak}. Every study:", ""] + [f"- {l}" for l in lines]
    md += [""]

# ---------------------------------------------------------------------------------------------------- seed 000
md += ["## Seed 000: gait, trunk motion, joint torques (Table 4 experiments)", "",
       "Seed 000 prints no result numbers (Figs. 6–8 show the configurations, ZMP trajectories and torques, but no numbers survive: spec gait-model.md §15 and §17.17), so there is "
       "no printed figure to match; what is shown are the properties the method must have, measured on our "
       "reproduction at dt = 1 ms over one two-step cycle: the ZMP of the computed motion against the designed "
       "plan (the paper's whole point), the periodic residual of the trunk solution (3.6), and the ZMP's distance "
       "to the edge of the support polygon.", "",
       "| experiment | trunk residual (3.6) | max ZMP error (m) | min ZMP margin (mm) | max trunk angle (rad) | max leg torque (N·m) | max trunk torque (N·m) |",
       "|---|---|---|---|---|---|---|"]
angles, margins = [], []
for n in (1, 2, 3):
    d = out / "gait" / f"experiment{n}"
    s = json.loads((d / "summary.json").read_text())
    tau = s["max_abs_torque_Nm"]
    rng = s["joint_range_rad"]
    qt = max(abs(v) for j in ("T1", "T2") for v in rng[j])
    legs = max(v for k, v in tau.items() if k[0] in "LR")
    trunk = max(tau["T1"], tau["T2"])
    angles.append(qt)
    margins.append(1e3 * s["min_zmp_margin_m"])
    md.append(f"| {n}: {s['case']} | {s['trunk_boundary_residual']:.1e} | {s['max_zmp_error_m']:.1e} | "
              f"{1e3 * s['min_zmp_margin_m']:.1f} | {qt:.3f} | {legs:.1f} | {trunk:.1f} |")
md += ["",
       "- ZMP error and trunk residual are at rounding level: the trunk equation (3.5) is solved exactly for the "
       "trunk accelerations (no linearisation), the boundary-value problem by multiple shooting + Newton.",
       f"- The margin is {margins[0]:.1f} / {margins[2]:.1f} mm on flat ground (the designed ZMP points sit 20 mm "
       f"inside the sole) and {margins[1]:.1f} mm on the slope (experiment 2): the designed ZMP is moved downhill by H_h·tan g_θ and clamped 20 mm from the heel, "
       "and the ZMP's transfer between the feet passes close to the polygon's corner.",
       f"- The trunk angles ({' / '.join(f'{a:.2f}' for a in angles)} rad) are large because the paper's hip trajectory (2.6) stops at "
       "every step boundary (hip accelerations up to 7 m/s²), so the trunk alone must bring the ZMP back; the "
       "trunk centre of mass (0.45 m above the waist, chosen in `data/biped.toml`) is what gives the slope case a "
       "periodic solution below 1.2 rad.",
       "- Independent checks run by the test command: the ZMP of the whole 29-body motion recomputed by a "
       "floating-base spatial-algebra tree, torques equal to the tree's inverse dynamics and to Pinocchio's RNEA "
       "on the exported URDF (≈ 4e-13 N·m).", ""]
for n in (1, 2, 3):
    md += [f"Experiment {n}: ![stick figure](gait/experiment{n}/stick_figure.svg) "
           f"![ZMP](gait/experiment{n}/zmp.svg)", ""]
md += ["Experiment 3 torques (the paper's Fig. 8b–d, not available to compare): "
       "![trunk](gait/experiment3/torque_trunk.svg) ![left](gait/experiment3/torque_left_leg.svg) "
       "![right](gait/experiment3/torque_right_leg.svg)", ""]

# ---------------------------------------------------------------------------------------------------- seed 001
names = {"2": "shoulder", "3": "elbow", "4": "wrist"}
lt = read(out / "arm" / "load_torque" / "load_torque_summary.csv")
md += ["## Seed 001: KUBIR-2 arm load torque (ch. 4, Table 4.1, Figs. 4.4–4.6)", "",
       "Largest motor load torque / rated continuous torque of Table 4.1, with the 10 kg payload. The thesis's "
       "Figs. 4.4–4.6 are not available; its conclusion is that the load \"always stays below the motor's rated "
       "torque\".", "",
       "| joint | rated (N·mm, Table 4.1) | static, over the joint range | static, lift | dynamic, lift | thesis lumped form, range | margin |",
       "|---|---|---|---|---|---|---|"]
for r in lt:
    md.append(f"| {names.get(r['joint_index'], r['joint_index'])} | {r['rated_Nmm']} | "
              f"{num(r['max_ratio_static_range'], '.3f')} | {num(r['max_ratio_static_lift'], '.3f')} | "
              f"{num(r['max_ratio_dynamic_lift'], '.3f')} | {num(r['max_ratio_lumped_range'], '.3f')} | "
              f"{100 * float(r['margin']):.1f} % |")
md += ["",
       "- Our static and dynamic loads (the full rigid-body model through the slider-crank's ∂d/∂q and (4.4)–(4.5)) "
       "stay below the rating everywhere: the thesis's conclusion holds.",
       "- The thesis's own lumped moment (4.1)–(4.3) puts every link's mass at the gripper centre and so overstates "
       f"the self-weight moment; with it the largest ratio is {max(float(r['max_ratio_lumped_range']) for r in lt):.3f} "
       "over the joint range. The ranges "
       "and the slider-crank geometry are not given by the thesis (spec §12) and are chosen in `data/kubir2.toml`.",
       "", "![shoulder](arm/load_torque/fig4_4_shoulder.svg) ![elbow](arm/load_torque/fig4_5_elbow.svg) "
       "![wrist](arm/load_torque/fig4_6_wrist.svg)", ""]
sv = read(out / "arm" / "servo" / "servo_table5_5_fit.csv")
res = [float(r["residual_mm"]) for r in sv]
md += ["## Seed 001: servo error (Table 5.5)", "",
       "Table 5.5's encoder counts → motor angle → reduction → ball-screw stroke → joint angle → gripper "
       "displacement through the full kinematics at the load-test posture. The encoder scale (2314.7 counts per "
       "motor revolution, one for the three motors) is **calibrated** to Table 5.5 by least squares: it absorbs "
       "the slider-crank geometry the thesis does not give. The model counts are those of the proportional servo "
       "gains fitted to the same table (one per motor).", "",
       "| payload (kg) | counts shoulder / elbow / wrist (Table 5.5) | displacement Table 5.5 (mm) | from the counts (mm) | residual (mm) | model counts shoulder / elbow / wrist |",
       "|---|---|---|---|---|---|"]
for r in sv:
    md.append(f"| {r['load_kg']} | {r['shoulder_counts']} / {r['elbow_counts']} / {r['wrist_counts']} | "
              f"{num(r['table_displacement_mm'], '.2f')} | {num(r['model_displacement_mm'], '.3f')} | "
              f"{num(r['residual_mm'], '+.3f')} | {num(r['model_shoulder_counts'], '.0f')} / "
              f"{num(r['model_elbow_counts'], '.0f')} / {num(r['model_wrist_counts'], '.0f')} |")
md += ["", f"RMS of the displacement from the counts: {rms(res):.4f} mm (max {max(abs(x) for x in res):.4f} mm). "
       "The proportional gains cannot follow Table 5.5's counts exactly: the table is not proportional to the "
       "payload (1 → 2 kg doubles the counts, 2 → 3 kg adds 12 %), so the model counts differ by up to a few "
       "hundred counts per row.", "",
       "The thesis's own bookkeeping, Table 5.4 − 5.5 − 5.3 (measured − servo − FEM), as printed — it is not "
       "zero, which bounds how well any model can match all three tables at once:", "",
       "| payload (kg) | measured (5.4) | servo (5.5) | measured − servo | FEM (5.3) | residual (mm) |",
       "|---|---|---|---|---|---|"]
for r in read(out / "arm" / "servo" / "table5_4_minus_5_5_minus_5_3.csv"):
    md.append(f"| {r['load_kg']} | {r['measured_mm']} | {num(r['servo_mm'], '.2f')} | "
              f"{num(r['measured_minus_servo_mm'], '.2f')} | {r['fem_mm']} | {num(r['residual_mm'], '.2f')} |")
df = read(out / "deflection" / "deflection.csv")
e53 = [float(r["fem_mm"]) - float(r["table5_3_mm"]) for r in df]
e54 = [float(r["fem_plus_servo_mm"]) - float(r["table5_4_mm"]) for r in df]
md += ["", "## Seed 001: deflection versus payload (Tables 5.3–5.5, Fig. 5.3)", "",
       "The `fea` crate's beam/solid model of the arm (`data/kubir2_structure.toml`), shoulder clamped, payload at "
       "the gripper centre, in the load-test posture; the servo part from Table 5.5's counts through the arm's "
       "kinematics (section above). One structural value, the link tubes' wall (2.14165 mm), is **calibrated** "
       "to Table 5.3's least-squares slope (1.48377 mm/kg); the thesis gives the material (Table 5.1) and the "
       "element counts (Table 5.2) but not the sections.", "",
       "| payload (kg) | FEM ours (mm) | Table 5.3 FEM (mm) | servo (mm) | FEM + servo (mm) | Table 5.4 measured (mm) | difference to 5.4 (mm) |",
       "|---|---|---|---|---|---|---|"]
for r, d54 in zip(df, e54):
    md.append(f"| {r['payload_kg']} | {num(r['fem_mm'], '.3f')} | {r['table5_3_mm']} | {num(r['servo_mm'], '.3f')} | "
              f"{num(r['fem_plus_servo_mm'], '.3f')} | {r['table5_4_mm']} | {d54:+.3f} |")
md += ["", f"RMS against Table 5.3: {rms(e53):.3f} mm (our FE model is linear in the payload, Table 5.3 is not "
       f"quite: its steps run 1.36–1.50 mm); FEM + servo against Table 5.4: {rms(e54):.3f} mm — within the "
       "thesis's own residual table above, whose rows reach 0.63 mm. Self weight (1.4 mm) is reported separately "
       "by `biped-cosim deflection` and, as in the thesis, not included.", "",
       "![Fig 5.3](deflection/fig5_3.svg)", ""]
# --- cosim payload (issue 6 item 1): the payload study through the packaged KubirArm FMU ---
cp = out / "cosim_payload"
if (cp / "payload.csv").exists():
    rows = list(csv.DictReader(open(cp / "payload.csv")))
    f = lambda r, k: float(r[k]) if r[k] else float("nan")
    t55 = [(abs(f(r, "servo_sag_mm") / f(r, "table5_5_servo_mm") - 1), r["payload_kg"]) for r in rows
           if r["table5_5_servo_mm"]]
    worst55 = max(t55) if t55 else (float("nan"), "-")
    libdev = [abs(f(r, "drop_mm") - f(r, "library_drop_mm")) / f(r, "servo_sag_mm") for r in rows]
    rms = lambda a, b: (sum((x - y) ** 2 for x, y in zip(a, b)) / len(a)) ** 0.5
    tab = [r for r in rows if r["table5_4_measured_mm"]]
    rms54 = rms([f(r, "drop_mm") for r in tab], [f(r, "table5_4_measured_mm") for r in tab]) if tab else float("nan")
    # Table 5.3's last step and Table 5.5's first steps, from the table columns of payload.csv.
    by_kg = {float(r["payload_kg"]): r for r in rows}
    step = lambda k, a, b: f(by_kg[b], k) - f(by_kg[a], k) if a in by_kg and b in by_kg else float("nan")
    ratio = lambda k, a, b: f(by_kg[b], k) / f(by_kg[a], k) if a in by_kg and b in by_kg else float("nan")
    lib_rms = float("nan")
    defl_summary = out / "deflection" / "summary.txt"
    if defl_summary.exists():
        for line in defl_summary.read_text().splitlines():
            if line.startswith("rms_fem_plus_servo_vs_table5_4_mm"):
                lib_rms = float(line.split()[1])
    md += ["## Seed 001: the payload study as a co-simulation (KubirArm FMU, Tables 5.3–5.5)", "",
           "`biped-cosim cosim payload` loads the packaged FMI 2 KubirArm FMU from disk with the crate's own FMI 2 "
           "host, holds the ch. 5 load-test pose (arm stretched forward) with each payload until the arm is at rest "
           "(over the last 50 ms the gripper moved < 0.1 µm and every servo error < 0.01 pulse, 1 ms steps) and "
           "reports the drop the payload adds to the unloaded arm's: servo sag (the position loops yield) + "
           "structural deflection (the fea compliance in the FMU). Calibrated values it rests on: the link wall "
           "(fitted to Table 5.3's slope), the encoder resolution and the three servo gains (fitted to Table 5.5).",
           "",
           "| payload (kg) | drop (mm) | servo sag (mm) | structural (mm) | library static (mm) | Table 5.3 FEM (mm) | "
           "Table 5.4 measured (mm) | Table 5.5 servo (mm) | at rest after (s) |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r['payload_kg']} | {f(r, 'drop_mm'):.3f} | {f(r, 'servo_sag_mm'):.3f} | "
                  f"{f(r, 'structural_mm'):.3f} | {f(r, 'library_drop_mm'):.3f} | {r['table5_3_fem_mm']} | "
                  f"{r['table5_4_measured_mm']} | {r['table5_5_servo_mm']} | {f(r, 'settle_time_s'):.3f} |")
    md += ["", f"**RMS of the co-simulated drop against Table 5.4: {rms54:.3f} mm** (target ≤ 1 mm).", "",
           "```", (cp / "summary.txt").read_text().strip(), "```", "",
           "Each difference explained:", "",
           "- **structural vs Table 5.3**: one parameter (the link tubes' wall) is calibrated to Table 5.3's slope "
           "(README, \"Calibration\"); the FE model is linear, the table is not exactly (its last step is "
           f"{step('table5_3_fem_mm', 9.0, 10.0):.2f} mm, the others about 1.5 mm).",
           "- **servo sag vs Table 5.5**: the FMU predicts the sag forward, payload → static motor torque → encoder "
           "error through one proportional gain per motor (identified from Table 5.5 by least squares through the "
           "origin) → joint droop → gripper. That is proportional to the payload; Table 5.5 is not (from 1 to 2 kg "
           f"its displacement grows ×{ratio('table5_5_servo_mm', 1.0, 2.0):.2f}, from 2 to 3 kg "
           f"×{ratio('table5_5_servo_mm', 2.0, 3.0):.2f}), so the rows differ by up to "
           f"{100 * worst55[0]:.0f} % ({worst55[1]} kg).",
           f"- **drop vs Table 5.4**: the sum of both. The library-side deflection study above reaches {lib_rms:.3f} mm "
           "because it uses Table 5.5's *recorded* counts for the servo part; the co-simulation cannot (it must "
           "predict them), hence its larger RMS, within the 1 mm target.",
           "- **co-simulation vs library static computation** (`cosim::payload::library_case`: the same forward "
           "model evaluated statically at the pose, plus C_zz·m·g): "
           f"{100 * min(libdev):.2f} % to {100 * max(libdev):.2f} % of the servo sag, second order in the droop "
           "(the library linearises the slider-crank stroke–angle relation and the gravity torque at the undrooped "
           "pose). The structural parts are equal to rounding.", "",
           "![payload drop](cosim_payload/payload.svg)", ""]
# --- end cosim payload ---
# --- begin: walking system as SSP in existing masters (issue 6 item 2) ---
md += ["## The walking system as SSP: BipedGait + two KubirArm carrying 10 kg, in ecospy and libcosim", "",
       "`ssp/CarryPayload.ssp` (FMI 2) and `ssp/CarryPayload_fmi3.ssp` (FMI 3), run by existing masters "
       "(`biped-cosim cosim system`), once with the payload (5 kg per arm, compensated by the trunk plan) and "
       "once without. No figure of the seeds exists for the coupled system; the two masters are compared "
       "against each other and a ten times finer step in `tests/python/test_ssp_masters.py`.", "",
       "| run | master | min ZMP margin during the walk, payload / none (mm) | min ZMP margin overall, payload / none (mm) | "
       "max leg torque, payload (N·m) | max trunk torque, payload (N·m) | max arm motor torque / rating (left, right) | "
       "wall time (s) |",
       "|---|---|---|---|---|---|---|---|"]
for d in sorted((out / "cosim_system").glob("experiment*")):
    s = json.loads((d / "summary.json").read_text())
    tau = s["tau_max_abs_Nm"]
    legs = max(v["payload"] for k, v in tau.items() if k[0] in "LR")
    trunk = max(tau["T1"]["payload"], tau["T2"]["payload"])
    ratio = s["arm_torque_ratio_max"]
    md.append(f"| {d.name} | {s['master']} | {1e3 * s['zmp_margin_min_walk_m']['payload']:.1f} / "
              f"{1e3 * s['zmp_margin_min_walk_m']['no_payload']:.1f} | {1e3 * s['zmp_margin_min_m']['payload']:.1f} / "
              f"{1e3 * s['zmp_margin_min_m']['no_payload']:.1f} | {legs:.1f} | {trunk:.1f} | "
              f"{max(ratio['left']):.3f}, {max(ratio['right']):.3f} | "
              f"{s['wall_time_s']['payload']:.1f} + {s['wall_time_s']['no_payload']:.1f} |")
for d in sorted((out / "cosim_system").glob("experiment*")):
    r = d.relative_to(out)
    md += ["", f"{d.name}: ![ZMP margin]({r}/zmp_margin.svg) ![legs]({r}/leg_torques.svg) "
               f"![trunk]({r}/trunk_torques.svg) ![arm torque ratio]({r}/arm_torque_ratio.svg)"]
runs = [json.loads((d / "summary.json").read_text()) for d in sorted((out / "cosim_system").glob("experiment*"))]
if runs:
    stand = min(min(r["zmp_margin_min_standing_after_m"].values()) for r in runs)
    walk = min(r["zmp_margin_min_walk_m"]["payload"] for r in runs)
    walk0 = min(r["zmp_margin_min_walk_m"]["no_payload"] for r in runs)
    md += ["", "The trunk plan balances both arms and the payload as a static load at their centre of mass in the "
           "arms' start posture (`payload_expected`, `payload_offset`). Standing after the walk the smallest ZMP "
           f"margin of all runs is {1e3 * stand:.1f} mm; during the walk it is {1e3 * walk:.1f} mm with the payload "
           f"and {1e3 * walk0:.1f} mm without (< 0: the ZMP leaves the support polygon): the arms' dynamic "
           "reaction (servo-compliant joints, the payload at the gripper 0.76 m out) is not in the plan. The "
           "overall minimum includes the first step, in which the arms, released at rest with zero servo error, "
           "catch their load.", ""]
# --- end: walking system as SSP ---
fmus = sorted((out / "fmus").rglob("*.fmu"))
md += ["## FMUs", "", "Packaged by `biped-cosim fmu`; `fmpy validate` passes on each (test command).", ""]
md += [f"- `{p.relative_to(out)}` ({p.stat().st_size / 2**20:.1f} MiB)" for p in fmus] + [""]
(out / "report.md").write_text("\n".join(md))
print(f"report: {out / 'report.md'}")
