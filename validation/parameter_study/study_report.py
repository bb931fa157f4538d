"""The study's outputs beside the PNGs: claims.csv, record.json (every parameter,
each run's integrator statistics and CPU time) and report.md."""
import csv
import json
import os
import platform


import study_plots
from investigations import investigation_tables
from report_text import DISCUSSION, EQ28, INTRO  # the words that go with the numbers

CSV_FIELDS = ["id", "paper", "measure", "value_text", "threshold_text", "verdict", "pin_value_text", "pin_verdict",
              "expected", "reason"]


def write_claims_csv(results, path):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in results:
            w.writerow(r)


def _json_value(v):
    if isinstance(v, (list, tuple)):
        return [float(x) for x in v]
    return None if v is None else float(v)


def write_record(path, args, duration, figs, configs, dirs, runs, results, sanity, timing):
    record = {
        "command": "validation/parameter_study/run_study.py" + (" --reduced" if args.reduced else ""),
        "flexmech": os.path.abspath(args.flexmech),
        "window_s": duration,
        "initial_state": "undeformed, every shaft at its nominal speed (scene files)",
        "figures": {f.name: {"title": f.title, "curves": [{"label": c.label, "config": c.config.label()}
                                                          for c in f.curves]} for f in figs},
        "runs": [],
        "claims": [{**{k: r[k] for k in CSV_FIELDS}, "value": _json_value(r["value"]),
                    "pin_value": _json_value(r["pin_value"])} for r in results],
        "sanity": sanity,
        "timing": timing,
        "host": {"machine": platform.machine(), "python": platform.python_version(), "cpus": os.cpu_count()},
    }
    for c in configs:
        rec = runs[c][0]
        record["runs"].append({
            "scene": c.scene, "overrides": list(c.overrides), "dir": os.path.abspath(dirs[c]),
            "status": rec.get("status"), "cpu_time_s": rec.get("cpu_time_s"), "wall_time_s": rec.get("wall_time_s"),
            "integrator": rec.get("integrator"), "flexmech_version": rec.get("flexmech_version"),
            "simbody_version": rec.get("simbody_version"), "resolved_scene": rec.get("resolved_scene"),
        })
    if not args.reduced:
        record["eq28"] = study_plots.eq28_effect(runs)
        record["investigations"] = [{"title": t, "header": h, "rows": r, "note": n}
                                    for t, h, r, n in investigation_tables(runs)]
    with open(path, "w") as f:
        json.dump(record, f, indent=1)


def _table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"]
    lines += ["| " + " | ".join(str(x).replace("|", "\\|") for x in row) + " |" for row in rows]
    return "\n".join(lines)


def write_markdown(path, args, duration, figs, configs, runs, results, sanity, timing, pngs):
    cpu = timing["runs_cpu_s_recorded"]
    lines = ["# The paper's parameter study (Figs. 7-16) and its ten claims", ""]
    lines += [INTRO.format(window=duration, n=len(configs), cpu=cpu, cpu_min_2=cpu / 2 / 60, wall=timing["sweeps_wall_s"],
                           cmd="run_study.py" + (" --reduced" if args.reduced else "")), ""]
    passed = sum(r["verdict"] == "pass" for r in results)
    lines += ["## Claims", "", f"{passed} of {len(results)} measures pass. Threshold rules: `claims.py` "
              "(fixed before the study was run). v is judged in the paper's rod frame (Eq. 29); the "
              "displaced-pin frame is shown for information.", ""]
    lines.append(_table(["claim", "paper says", "measured", "value", "threshold", "verdict", "pin frame",
                         "expected"],
                        [[r["id"], r["paper"], r["measure"], r["value_text"], r["threshold_text"],
                          f"**{r['verdict']}**", f"{r['pin_value_text']} ({r['pin_verdict']})", r["expected"]]
                         for r in results]))
    lines += ["", "## Where the model and the paper disagree, and why", "", DISCUSSION, ""]
    reasons = [r for r in results if r["reason"]]
    if reasons:
        lines.append(_table(["claim", "reason found"], [[r["id"], r["reason"]] for r in reasons]))
        lines.append("")
    if not args.reduced:
        lines += ["## Investigations (extra runs and measures; nothing tuned)", ""]
        for title, header, rows, note in investigation_tables(runs):
            lines += [f"### {title}", "", _table(header, rows), ""]
            if note:
                lines += [note, ""]
        lines += ["## Printed Eq. (28) against the exact geometry at l_c = 0.1 l_g", "", EQ28, "",
                  "![eq28](eq28.png)", ""]
        lines.append(_table(["scene", "quantity", "peak exact", "peak printed", "max abs difference",
                             "rel. RMS difference"],
                            [[e["scene"], e["quantity"], f"{e['peak_exact']:.4g}", f"{e['peak_printed']:.4g}",
                              f"{e['max_abs_difference']:.3g}", f"{100 * e['relative_rms_difference']:.2f} %"]
                             for e in study_plots.eq28_effect(runs)]))
        lines += ["", "Of the paper-frame difference (RMS), the part left once the frame error alone, "
                  "L (phi_exact - phi_printed)(phi0 = -100 t), is taken away:", ""]
        lines += [f"- {e['scene']}: RMS difference {e['rms_difference']:.3g} m, less the frame error "
                  f"{e['rms_difference_less_frame_error']:.3g} m"
                  for e in study_plots.eq28_effect(runs) if e["quantity"] == "tip_v_m"]
        lines.append("")
    lines += ["## Figures", ""]
    for f in figs:
        lines += [f"### {f.title}", ""]
        for p in pngs:
            if p == f.name + ".png" or p.startswith(f.name + "_") and not (f.name == "fig15" and "kb1e6" in p):
                lines.append(f"![{p}]({p})")
        lines.append("")
    lines += ["## Runs", "", "Every run completed and no probe is NaN." if all(s["ok"] for s in sanity)
              else "SOME RUNS FAILED (see the table).", ""]
    rows = []
    for c in configs:
        rec = runs[c][0]
        integ = rec.get("integrator", {})
        rows.append([c.label(), rec.get("status"), f"{rec.get('cpu_time_s', 0):.1f}", integ.get("steps_taken", ""),
                     integ.get("error_test_failures", "")])
    lines.append(_table(["configuration", "status", "CPU [s]", "steps", "error-test failures"], rows))
    lines.append("")
    with open(path, "w") as f:
        f.write("\n".join(lines))
