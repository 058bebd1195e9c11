#!/usr/bin/env python3
"""Scores and tables for bench/robustness.sh (standard library only).

  robustness_report.py gt-hash BUNDLE
      sha256 over every demos/*/scene_gt.json and demos/*/demo.json of a
      bundle (the exact trajectories and the true goals), in name order.
  robustness_report.py point --out F --bundle B [--meta K=V ...] --method NAME=DECISIONS.json ...
      scores each method's decisions export against the bundle's demo.json
      files and writes one JSON object for the grid point.
  robustness_report.py brief POINT.json
      one line: each method's success/F1_blk.
  robustness_report.py report --limit-dir D [--csv F] [--markdown F] [--plot-data F --plot-at D,O] POINT.json ...
      the table (standard output), the CSV, a markdown form and the plot's
      data file, rows in grid order (noise, dropouts, outliers, spin).

Metrics as in FORMATS.md ("Evaluation export"): success is 1 when the
recognized goal equals the true goal exactly; F1_blk is the F1 of predicted
against true atoms restricted to atoms naming the blocking object (both empty
counts 1.0); each averaged over the demos.
"""

import argparse
import hashlib
import json
import os
import re
import sys

METHODS = ["ours", "task-predicates", "final-state"]
LABELS = {"ours": "ours", "task-predicates": "task pred.", "final-state": "final state"}
ATOM = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*\((.*)\)\s*$")


def atom_args(atom):
    match = ATOM.match(atom)
    if not match:
        return []
    return [a.strip() for a in match.group(2).split(",")]


def ratio(numerator, denominator, other_empty):
    if denominator == 0:
        return 1.0 if other_empty else 0.0
    return numerator / denominator


def f1(predicted, truth):
    if not predicted and not truth:
        return 1.0
    hits = len(predicted & truth)
    precision = ratio(hits, len(predicted), not truth)
    recall = ratio(hits, len(truth), not predicted)
    return 2 * precision * recall / (precision + recall) if precision + recall > 0 else 0.0


def naming(atoms, obj):
    if not obj:
        return set()
    return {a for a in atoms if obj in atom_args(a)}


def read_truth(bundle):
    truth = {}
    demos = os.path.join(bundle, "demos")
    for demo in sorted(os.listdir(demos)):
        path = os.path.join(demos, demo, "demo.json")
        if not os.path.isfile(path):
            continue
        with open(path) as f:
            info = json.load(f)
        truth[demo] = (set(info.get("goal", [])), info.get("blocking_object", "") or "")
    return truth


def score(decisions_path, truth):
    with open(decisions_path) as f:
        export = json.load(f)
    recognized = {d["demo"]: set(d.get("goal", [])) for d in export["demos"]}
    segments = sum(len(d.get("segments", [])) for d in export["demos"])
    missing_demos = sorted(set(truth) - set(recognized))
    success = 0.0
    f1_blk = 0.0
    failures = []
    for demo, (goal, blocking) in truth.items():
        predicted = recognized.get(demo, set())
        if predicted == goal:
            success += 1
        else:
            failures.append({"demo": demo, "missing": sorted(goal - predicted), "extra": sorted(predicted - goal)})
        f1_blk += f1(naming(predicted, blocking), naming(goal, blocking))
    n = len(truth)
    return {
        "run": export.get("run", {}).get("id"),
        "method": export.get("run", {}).get("method"),
        "demos": n,
        "success": success / n if n else 0.0,
        "f1_blk": f1_blk / n if n else 0.0,
        "segments": segments,
        "demos_without_goal": missing_demos,
        "failures": failures,
    }


def cmd_gt_hash(args):
    digest = hashlib.sha256()
    demos = os.path.join(args.bundle, "demos")
    for demo in sorted(os.listdir(demos)):
        for name in ("scene_gt.json", "demo.json"):
            path = os.path.join(demos, demo, name)
            if os.path.isfile(path):
                digest.update(f"{demo}/{name}\0".encode())
                with open(path, "rb") as f:
                    digest.update(f.read())
    print(digest.hexdigest())


def parse_value(text):
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    return text


def brief(point):
    """One line: each method's success/F1_blk, ours first."""
    names = [m for m in METHODS if m in point["methods"]] + [m for m in point["methods"] if m not in METHODS]
    return "  ".join(f"{LABELS.get(m, m)} {point['methods'][m]['success']:.2f}/{point['methods'][m]['f1_blk']:.2f}"
                     for m in names)


def cmd_brief(args):
    with open(args.point) as f:
        print(brief(json.load(f)))


def cmd_point(args):
    truth = read_truth(args.bundle)
    point = {}
    for item in args.meta or []:
        key, _, value = item.partition("=")
        point[key] = parse_value(value)
    point["methods"] = {}
    for item in args.method:
        name, _, path = item.partition("=")
        point["methods"][name] = score(path, truth)
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(point, f, indent=1, sort_keys=True)
    os.replace(tmp, args.out)
    print(brief(point))


def fmt(x, digits=2):
    return "-" if x is None else f"{x:.{digits}f}"


def fmt3(x):
    return fmt(x, 3)


def signed3(x):
    return "-" if x is None else f"{x:+.3f}"


def signed(x):
    return "-" if x is None else f"{x:+.2f}"


def cmd_report(args):
    points = []
    for path in args.points:
        with open(path) as f:
            points.append(json.load(f))
    limits = {}
    for point in points:
        h = point["gt_hash"]
        if h not in limits:
            with open(os.path.join(args.limit_dir, f"limit-{h}.json")) as f:
                limits[h] = json.load(f)

    spin_order = {"off": 0, "on": 1}
    points.sort(key=lambda p: (p["noise_mm"], p["dropout_pct"], p["outliers_pct"], spin_order.get(p["spin"], 2)))
    rows = []
    for p in points:
        lim = limits[p["gt_hash"]]["methods"]
        m = p["methods"]
        row = {
            "noise_mm": p["noise_mm"], "dropout_pct": p["dropout_pct"], "outliers_pct": p["outliers_pct"],
            "spin": p["spin"],
        }
        for name in METHODS:
            key = name.replace("-", "_")
            row[f"{key}_success"] = m[name]["success"]
            row[f"{key}_f1_blk"] = m[name]["f1_blk"]
        for name in METHODS:
            key = name.replace("-", "_")
            row[f"limit_{key}_success"] = lim[name]["success"]
            row[f"limit_{key}_f1_blk"] = lim[name]["f1_blk"]
        row["ours_minus_limit_success"] = m["ours"]["success"] - lim["ours"]["success"]
        row["ours_minus_limit_f1_blk"] = m["ours"]["f1_blk"] - lim["ours"]["f1_blk"]
        row["ours_over_limit_success"] = (m["ours"]["success"] / lim["ours"]["success"]
                                          if lim["ours"]["success"] > 0 else None)
        row["ours_segments"] = m["ours"]["segments"]
        row["limit_segments"] = lim["ours"]["segments"]
        row["seconds"] = p.get("seconds")
        row["ours_failing_demos"] = " ".join(
            f"{x['demo']}(-{'+'.join(x['missing']) or '0'};+{'+'.join(x['extra']) or '0'})"
            for x in m["ours"]["failures"])
        row["gt_hash"] = p["gt_hash"][:16]
        rows.append(row)

    # Table on standard output.
    header = (f"{'noise':>5} {'drop':>4} {'outl':>4} {'spin':>4} | {'ours':>11} | {'task pred.':>11} | "
              f"{'final state':>11} | {'limit (ours)':>12} | {'ours - limit':>12} | {'ours/':>5}")
    sub = (f"{'mm':>5} {'%':>4} {'%':>4} {'':>4} | {'succ':>5} {'F1blk':>5} | {'succ':>5} {'F1blk':>5} | "
           f"{'succ':>5} {'F1blk':>5} | {'succ':>6} {'F1blk':>5} | {'succ':>6} {'F1blk':>5} | {'limit':>5}")
    print(header)
    print(sub)
    print("-" * len(sub))
    for r in rows:
        print(f"{r['noise_mm']:>5g} {r['dropout_pct']:>4g} {r['outliers_pct']:>4g} {r['spin']:>4} | "
              f"{fmt(r['ours_success']):>5} {fmt(r['ours_f1_blk']):>5} | "
              f"{fmt(r['task_predicates_success']):>5} {fmt(r['task_predicates_f1_blk']):>5} | "
              f"{fmt(r['final_state_success']):>5} {fmt(r['final_state_f1_blk']):>5} | "
              f"{fmt(r['limit_ours_success']):>6} {fmt(r['limit_ours_f1_blk']):>5} | "
              f"{signed(r['ours_minus_limit_success']):>6} {signed(r['ours_minus_limit_f1_blk']):>5} | "
              f"{fmt(r['ours_over_limit_success']):>5}")

    # Summary.
    print()
    for h, lim in limits.items():
        used = sum(1 for p in points if p["gt_hash"] == h)
        lm = lim["methods"]
        print(f"limit (exact poses, so the segmenter's segments on them; ours with planner_exact=1): "
              f"ours {lm['ours']['success']:.2f}/{lm['ours']['f1_blk']:.2f}, "
              f"task pred. {lm['task-predicates']['success']:.2f}/{lm['task-predicates']['f1_blk']:.2f}, "
              f"final state {lm['final-state']['success']:.2f}/{lm['final-state']['f1_blk']:.2f} "
              f"(success/F1_blk; {lm['ours']['segments']} segments)")
        print(f"  computed once from scene_gt.json + demo.json sha256 {h[:16]}..., "
              f"reused for {used} of {len(points)} grid point(s)")
    if len(limits) > 1:
        print(f"WARNING: {len(limits)} different ground truths among the bundles: each row uses its own limit")
    diffs = [r["ours_minus_limit_success"] for r in rows]
    if rows:
        within = sum(1 for d in diffs if d >= -0.03)
        worst = min(rows, key=lambda r: r["ours_minus_limit_success"])
        print(f"ours - limit (success): mean {sum(diffs) / len(diffs):+.3f}, "
              f"within 0.03 of the limit at {within} of {len(rows)} points; worst {worst['ours_minus_limit_success']:+.3f} "
              f"at {worst['noise_mm']:g} mm / {worst['dropout_pct']:g} % / {worst['outliers_pct']:g} % / spin {worst['spin']}")
        target = [r for r in rows if (r["noise_mm"], r["dropout_pct"], r["outliers_pct"], r["spin"]) == (10, 5, 1, "on")]
        for r in target:
            print(f"issue's target (10 mm, 5 % dropouts, 1 % outliers, spin on): ours {r['ours_success']:.3f} "
                  f"(F1_blk {r['ours_f1_blk']:.3f}), limit {r['limit_ours_success']:.3f}, "
                  f"difference {r['ours_minus_limit_success']:+.3f} (done when >= 0.93 and within 0.03)")
        failing = [r for r in rows if r["ours_failing_demos"]]
        if failing:
            print("demos ours gets wrong (-missing atoms;+extra atoms):")
            for r in failing:
                print(f"  {r['noise_mm']:g}/{r['dropout_pct']:g}/{r['outliers_pct']:g}/{r['spin']}: {r['ours_failing_demos']}")

    if args.csv:
        columns = list(rows[0].keys()) if rows else []
        with open(args.csv, "w") as f:
            f.write(",".join(columns) + "\n")
            for r in rows:
                cells = []
                for c in columns:
                    v = r[c]
                    if v is None:
                        cells.append("")
                    elif isinstance(v, float):
                        cells.append(f"{v:.4f}")
                    else:
                        text = str(v)
                        cells.append(f'"{text}"' if ("," in text or " " in text) else text)
                f.write(",".join(cells) + "\n")

    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write("| noise mm | dropouts % | outliers % | spin | ours succ. | ours F1_blk | task pred. succ. | "
                    "task pred. F1_blk | final state succ. | final state F1_blk | limit succ. | limit F1_blk | "
                    "ours − limit succ. | ours − limit F1_blk |\n")
            f.write("|" + " --- |" * 14 + "\n")
            for r in rows:
                f.write(f"| {r['noise_mm']:g} | {r['dropout_pct']:g} | {r['outliers_pct']:g} | {r['spin']} | "
                        f"{fmt3(r['ours_success'])} | {fmt3(r['ours_f1_blk'])} | "
                        f"{fmt3(r['task_predicates_success'])} | {fmt3(r['task_predicates_f1_blk'])} | "
                        f"{fmt3(r['final_state_success'])} | {fmt3(r['final_state_f1_blk'])} | "
                        f"{fmt3(r['limit_ours_success'])} | {fmt3(r['limit_ours_f1_blk'])} | "
                        f"{signed3(r['ours_minus_limit_success'])} | {signed3(r['ours_minus_limit_f1_blk'])} |\n")

    if args.plot_data:
        at = [float(x) for x in args.plot_at.split(",")]
        with open(args.plot_data, "w") as f:
            f.write(f"# success against noise at {at[0]:g} % dropouts, {at[1]:g} % outliers; "
                    "two blocks: spin off, spin on\n")
            f.write("# noise_mm ours task_pred final_state limit_ours limit_task_pred limit_final_state\n")
            written = 0
            for spin in ("off", "on"):
                block = sorted((r for r in rows if r["dropout_pct"] == at[0] and r["outliers_pct"] == at[1]
                                and r["spin"] == spin), key=lambda r: r["noise_mm"])
                if not block:
                    f.write("nan nan nan nan nan nan nan\n")
                for r in block:
                    f.write(f"{r['noise_mm']:g} {r['ours_success']:.4f} {r['task_predicates_success']:.4f} "
                            f"{r['final_state_success']:.4f} {r['limit_ours_success']:.4f} "
                            f"{r['limit_task_predicates_success']:.4f} {r['limit_final_state_success']:.4f}\n")
                    written += 1
                f.write("\n\n")
        if written == 0:
            print(f"plot: no grid point at {args.plot_at} (dropouts %, outliers %)", file=sys.stderr)
            sys.exit(3)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("gt-hash")
    p.add_argument("bundle")
    p.set_defaults(func=cmd_gt_hash)
    p = sub.add_parser("point")
    p.add_argument("--out", required=True)
    p.add_argument("--bundle", required=True)
    p.add_argument("--meta", action="append")
    p.add_argument("--method", action="append", required=True)
    p.set_defaults(func=cmd_point)
    p = sub.add_parser("brief")
    p.add_argument("point")
    p.set_defaults(func=cmd_brief)
    p = sub.add_parser("report")
    p.add_argument("--limit-dir", required=True)
    p.add_argument("--csv")
    p.add_argument("--markdown")
    p.add_argument("--plot-data")
    p.add_argument("--plot-at", default="5,1")
    p.add_argument("points", nargs="+")
    p.set_defaults(func=cmd_report)
    args = parser.parse_args()
    args.func(args)


if __name__ == "__main__":
    main()
