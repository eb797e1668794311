#!/usr/bin/python3
"""Writes the closed-loop results table (Markdown) from dodge-sim output directories.

    harness/tools/results_table.py OUT.md TITLE DIR...

Each DIR is what one `dodge-sim --out DIR` wrote (its summary.json). One row per DIR, in the
order given: scenario (", known" with --known-workspace), seeds, runs, collisions (of them with
a wall), goals reached, mean time to goal (of the runs that reached it), minimum separation
over all surfaces and to walkers and objects only.
The table is generated so that it cannot go stale: rerun it on new campaign directories.
Fails with one line naming the file and the problem, and writes OUT.md only when every DIR was
read (through a temporary file renamed at the end).
"""
import json
import os
import sys


def fail(message):
    print(f"results_table: {message}", file=sys.stderr)
    sys.exit(2)


def row(directory):
    path = os.path.join(directory, "summary.json")
    try:
        with open(path, encoding="utf-8") as f:
            s = json.load(f)
    except OSError as e:
        fail(f"{path}: cannot read ({e.strerror})")
    except json.JSONDecodeError as e:
        fail(f"{path}: not JSON ({e.msg}, line {e.lineno})")
    try:
        seeds = [r["seed"] for r in s["per_run"]]
        name = s["scenario"] + (", known" if s["known_workspace"] else "")
        runs = s["runs"]
        seed_range = f"{min(seeds)}–{max(seeds)}" if seeds else "—"
        collisions = f"{s['collisions']}" + (f" ({s['wall_collisions']} wall)" if s["wall_collisions"] else "")
        goals = f"{100.0 * s['goal_reached'] / runs:.0f} %" if runs else "—"
        sep = s["min_separation_m"]
        obstacles = s["min_obstacle_separation_m"]
        time_to_goal = s["mean_time_to_goal_s"]
    except (KeyError, TypeError, ZeroDivisionError) as e:
        fail(f"{path}: missing or malformed field ({e})")

    def metres(v):
        return "—" if v is None else f"{v:.3f} m"

    seconds = "—" if time_to_goal is None else f"{time_to_goal:.1f} s"
    return (f"| {name} | {seed_range} | {runs} | {collisions} | {goals} | {seconds} | "
            f"{metres(sep)} ({metres(obstacles)}) |")


def main(argv):
    if len(argv) < 4:
        fail("usage: results_table.py OUT.md TITLE DIR...")
    out, title, dirs = argv[1], argv[2], argv[3:]
    lines = [f"## {title}", "",
             "| scenario | seeds | runs | collisions | goals reached | mean time to goal | "
             "min separation (obstacles only) |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    lines += [row(d) for d in dirs]
    tmp = out + ".partial"
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write("\n".join(lines) + "\n")
        os.replace(tmp, out)
    except OSError as e:
        fail(f"{out}: cannot write ({e.strerror})")


if __name__ == "__main__":
    main(sys.argv)
