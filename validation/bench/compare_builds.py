#!/usr/bin/python3
"""Ratio of two builds' Google Benchmark timings, measured side by side: the two
bench binaries are run alternately, PAIRS times each, and every benchmark's CPU
time ratio (new / old) is taken within each pair; the report gives the median
ratio and the spread over pairs. Machines shared with other work change speed
between runs (seen here: the same binary 1.6x apart minutes apart), so only
ratios within a pair are meaningful.

usage: compare_builds.py OLD_BENCH NEW_BENCH FILTER PAIRS OUT_JSON OUT_MD
"""
import json
import statistics
import subprocess
import sys


def run(binary, flt):
    out = subprocess.run([binary, f"--benchmark_filter={flt}", "--benchmark_format=json", "--benchmark_min_time=0.5"],
                         check=True, capture_output=True, text=True).stdout
    return {b["name"]: b["cpu_time"] for b in json.loads(out)["benchmarks"]}


def main(argv):
    old, new, flt, pairs, out_json, out_md = argv[1], argv[2], argv[3], int(argv[4]), argv[5], argv[6]
    rows = []
    for k in range(pairs):
        a = run(old, flt)
        b = run(new, flt)
        rows.append({"old_us": a, "new_us": b})
        print(f"pair {k + 1}/{pairs}: " + ", ".join(f"{n} {b[n] / a[n]:.2f}" for n in a if n in b), flush=True)
    names = [n for n in rows[0]["old_us"] if n in rows[0]["new_us"]]
    summary = {}
    for n in names:
        ratios = [r["new_us"][n] / r["old_us"][n] for r in rows]
        summary[n] = {"median_ratio": statistics.median(ratios), "min_ratio": min(ratios), "max_ratio": max(ratios),
                      "old_us_median": statistics.median(r["old_us"][n] for r in rows),
                      "new_us_median": statistics.median(r["new_us"][n] for r in rows)}
    json.dump({"old": old, "new": new, "filter": flt, "pairs": rows, "summary": summary}, open(out_json, "w"), indent=1)
    lines = [f"# Two builds side by side ({pairs} alternating pairs)", "",
             f"old: `{old}`, new: `{new}`. CPU time per iteration; the ratio is new / old within each pair.", "",
             "| benchmark | old [us] (median) | new [us] (median) | new / old (median) | range over pairs |",
             "|---|---|---|---|---|"]
    for n, s in summary.items():
        lines.append(f"| {n} | {s['old_us_median']:.1f} | {s['new_us_median']:.1f} | {s['median_ratio']:.2f} | "
                     f"{s['min_ratio']:.2f} .. {s['max_ratio']:.2f} |")
    open(out_md, "w").write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv)
