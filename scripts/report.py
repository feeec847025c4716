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
fmus = sorted(str(p.relative_to(out)) for p in (out / "fmus").rglob("*.fmu"))
md += ["## FMUs", ""] + [f"- `{f}`" for f in fmus] + [""]
(out / "report.md").write_text("\n".join(md))
print(f"report: {out / 'report.md'}")
