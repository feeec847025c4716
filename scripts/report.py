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


md = ["# biped-cosim: reproduction of seeds 000 and 001", ""]
md += ["## Seed 000: gait, trunk motion, joint torques (Table 4 experiments)", "",
       "The paper prints no numbers (its Figs. 6–8 are lost); what is shown is our reproduction with the "
       "consistency figures the model must meet: the ZMP of the computed motion against the designed plan, the "
       "periodic residual of the trunk solution (3.6) and the ZMP's distance to the support-polygon edge.", "",
       "| experiment | trunk residual | max ZMP error (m) | min ZMP margin (m) | max trunk angle (rad) | max leg torque (N·m) | max trunk torque (N·m) |",
       "|---|---|---|---|---|---|---|"]
for n in (1, 2, 3):
    d = out / "gait" / f"experiment{n}"
    s = json.loads((d / "summary.json").read_text())
    tau = s["max_abs_torque_Nm"]
    rng = s["joint_range_rad"]
    qt = max(abs(v) for j in ("T1", "T2") for v in rng[j])
    legs = max(v for k, v in tau.items() if k[0] in "LR")
    trunk = max(tau["T1"], tau["T2"])
    md.append(f"| {n}: {s['case']} | {s['trunk_boundary_residual']:.1e} | {s['max_zmp_error_m']:.1e} | "
              f"{s['min_zmp_margin_m']:.4f} | {qt:.3f} | {legs:.1f} | {trunk:.1f} |")
for n in (1, 2, 3):
    md += ["", f"Experiment {n}: ![stick figure](gait/experiment{n}/stick_figure.svg) "
               f"![ZMP](gait/experiment{n}/zmp.svg)"]
md += ["", "Experiment 3 torques (Fig. 8b–d): ![trunk](gait/experiment3/torque_trunk.svg) "
           "![left](gait/experiment3/torque_left_leg.svg) ![right](gait/experiment3/torque_right_leg.svg)", ""]
md += ["## Seed 001: KUBIR-2 arm load torque (ch. 4, Table 4.1)", "", table(out / "arm" / "load_torque" / "load_torque_summary.csv"), "",
       "![shoulder](arm/load_torque/fig4_4_shoulder.svg) ![elbow](arm/load_torque/fig4_5_elbow.svg) "
       "![wrist](arm/load_torque/fig4_6_wrist.svg)", ""]
md += ["## Seed 001: servo error (Table 5.5)", "", table(out / "arm" / "servo" / "servo_table5_5_fit.csv"), "",
       "Table 5.4 − 5.5 − 5.3 residuals as printed:", "", table(out / "arm" / "servo" / "table5_4_minus_5_5_minus_5_3.csv"), ""]
md += ["## Seed 001: deflection versus payload (Tables 5.3–5.5, Fig. 5.3)", "", table(out / "deflection" / "deflection.csv"), "",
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
    md += ["## Seed 001: the payload study as a co-simulation (KubirArm FMU, Tables 5.3–5.5)", "",
           "`biped-cosim cosim payload` loads the packaged FMI 2 KubirArm FMU from disk with the crate's own FMI 2 "
           "host, holds the ch. 5 load-test pose (arm stretched forward) with each payload until the arm is at rest "
           "(over the last 50 ms the gripper moved < 0.1 µm and every servo error < 0.01 pulse, 1 ms steps) and "
           "reports the drop the payload adds to the unloaded arm's: servo sag (the position loops yield) + "
           "structural deflection (the fea compliance in the FMU).", "",
           "| payload (kg) | drop (mm) | servo sag (mm) | structural (mm) | library static (mm) | Table 5.3 FEM (mm) | "
           "Table 5.4 measured (mm) | Table 5.5 servo (mm) | at rest after (s) |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r['payload_kg']} | {f(r, 'drop_mm'):.3f} | {f(r, 'servo_sag_mm'):.3f} | "
                  f"{f(r, 'structural_mm'):.3f} | {f(r, 'library_drop_mm'):.3f} | {r['table5_3_fem_mm']} | "
                  f"{r['table5_4_measured_mm']} | {r['table5_5_servo_mm']} | {f(r, 'settle_time_s'):.3f} |")
    md += ["", "```", (cp / "summary.txt").read_text().strip(), "```", "",
           "Each difference explained:", "",
           "- **structural vs Table 5.3**: one parameter (the link tubes' wall) is calibrated to Table 5.3's slope "
           "(README, \"Calibration\"); the FE model is linear, the table is not exactly (its last step is 1.36 mm).",
           "- **servo sag vs Table 5.5**: the FMU predicts the sag forward, payload → static motor torque → encoder "
           "error through one proportional gain per motor (identified from Table 5.5 by least squares through the "
           "origin) → joint droop → gripper. That is proportional to the payload; Table 5.5's counts are not "
           "(1 → 2 kg doubles them, 2 → 3 kg adds 12 %), so the rows differ by up to "
           f"{100 * worst55[0]:.0f} % ({worst55[1]} kg).",
           "- **drop vs Table 5.4**: the sum of both. The library-side deflection study above reaches 0.231 mm "
           "because it uses Table 5.5's *recorded* counts for the servo part; the co-simulation cannot (it must "
           "predict them), hence its larger RMS, within the 1 mm target.",
           "- **co-simulation vs library static computation** (`cosim::payload::library_case`: the same forward "
           "model evaluated statically at the pose, plus C_zz·m·g): "
           f"{100 * min(libdev):.2f} % to {100 * max(libdev):.2f} % of the servo sag, second order in the droop (the library linearises the slider-crank stroke–angle relation and the "
           "gravity torque at the undrooped pose). The structural parts are equal to rounding.", "",
           "![payload drop](cosim_payload/payload.svg)", ""]
# --- end cosim payload ---
fmus = sorted(str(p.relative_to(out)) for p in (out / "fmus").rglob("*.fmu"))
md += ["## FMUs", ""] + [f"- `{f}`" for f in fmus] + [""]
(out / "report.md").write_text("\n".join(md))
print(f"report: {out / 'report.md'}")
