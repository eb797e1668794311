#!/usr/bin/env python3
"""Plots of a dodge-sim batch (harness/README.md): DIR/report/*.png from DIR/run-*/ logs.

    python3 harness/report.py DIR

top_view.png        the MAV's paths and the walkers' paths seen from above, with the room's walls, the
                    static obstacles (boxes with their yaw, cylinders), the geofence and the static
                    map of run 1 (static_map.csv: light grey cells, the map at the run's end; paler,
                    cells it reported earlier and had forgotten or seen through by then)
separation.png      distance MAV centre -> each obstacle's surface over time, every run (paper Fig. 5a)
separation_hist.png histogram of all those distances (Fig. 5b)
runtimes.png        box plots of the pipeline's per-call runtimes (Fig. 5c)
tracking_error.png  track position and velocity error against the truth over time
The report appears as DIR/report only when every plot is written (built in DIR/report.partial).
"""
import csv
import glob
import json
import os
import shutil
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402
import numpy as np  # noqa: E402

KIND_BOX, KIND_CYLINDER, KIND_WALKER = 0, 1, 2


def read_csv(path):
    """Columns of a CSV as a dict of lists (numbers where they parse)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    cols = {h: [] for h in header}
    for r in body:
        for h, v in zip(header, r):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(v)
    return cols


def runs_of(out_dir):
    runs = sorted(glob.glob(os.path.join(out_dir, "run-*")), key=lambda p: int(p.rsplit("-", 1)[1])
                  if p.rsplit("-", 1)[1].isdigit() else 0)
    return [r for r in runs if os.path.isdir(r) and not r.endswith(".partial")]


def obstacle_tracks(truth):
    """{id: (kind, t, x, y, z, ex, ey, ez, yaw, separation)} as numpy arrays."""
    out = {}
    ids = np.array(truth["id"], dtype=int)
    for oid in sorted(set(ids)):
        m = ids == oid
        sel = {k: np.array(v, dtype=float)[m] for k, v in truth.items() if k != "id"}
        out[oid] = sel
    return out


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def distance_axes(ax, xlabel, ylabel, title):
    """The labelling shared by the two distance plots: units, title, grid, legend."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)


def box_outline(ax, box, **style):
    """The x-y outline of a summary.json box {"min": [x, y, z], "max": [x, y, z]}."""
    (x0, y0, _), (x1, y1, _) = box["min"], box["max"]
    ax.plot([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], **style)


def static_map_cells(run):
    """(final, earlier): the x-y squares of static_map.csv's last snapshot, and those of earlier
    snapshots that are not in it, each as (x_min, y_min, x_max, y_max). Empty without the file."""
    path = os.path.join(run, "static_map.csv")
    if not os.path.exists(path):
        return [], []
    cells = read_csv(path)
    if not cells or not cells.get("frame"):
        return [], []
    last = max(cells["frame"])
    final, earlier = {}, {}
    for i, frame in enumerate(cells["frame"]):
        key = (int(cells["ix"][i]), int(cells["iy"][i]))
        square = (cells["x_min_m"][i], cells["y_min_m"][i], cells["x_max_m"][i], cells["y_max_m"][i])
        (final if frame == last else earlier)[key] = square
    return list(final.values()), [sq for key, sq in earlier.items() if key not in final]


def draw_cells(ax, squares, grey, label):
    if not squares:
        return
    patches = [Rectangle((x0, y0), x1 - x0, y1 - y0) for x0, y0, x1, y1 in squares]
    # Above the true obstacles (patches, zorder 1), below the paths (lines, zorder 2).
    ax.add_collection(PatchCollection(patches, facecolor=grey, edgecolor="none", alpha=0.7, zorder=1.5))
    ax.plot([], [], "s", color=grey, ms=8, label=label)  # the collection has no legend entry


def top_view(runs, radius, summary, path):
    fig, ax = plt.subplots(figsize=(9, 7))
    if summary.get("room"):
        known = summary.get("known_workspace")
        box_outline(ax, summary["room"], color="0.2", lw=2.5,
                    label="walls (known to the planner)" if known else "walls (not known to the planner)")
    if summary.get("geofence"):
        box_outline(ax, summary["geofence"], color="tab:red", lw=1.2, ls=":", label="geofence")
    truth = obstacle_tracks(read_csv(os.path.join(runs[0], "obstacles_truth.csv")))
    for oid, o in truth.items():
        kind = int(o["kind"][0])
        if kind == KIND_WALKER:
            ax.plot(o["px"], o["py"], "--", lw=1.5, label=f"walker {oid} path (run 1)")
        elif kind == KIND_CYLINDER:
            ax.add_patch(plt.Circle((o["px"][0], o["py"][0]), o["ex"][0], color="0.4", alpha=0.6))
            # The outline over the map's cells, which would hide the obstacle they cover.
            ax.add_patch(plt.Circle((o["px"][0], o["py"][0]), o["ex"][0], fill=False, ec="0.1", lw=0.8,
                                    zorder=2.2))
        else:
            c, s = np.cos(o["yaw"][0]), np.sin(o["yaw"][0])
            hx, hy = o["ex"][0] / 2, o["ey"][0] / 2
            corners = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy], [-hx, -hy]])
            rot = corners @ np.array([[c, s], [-s, c]])
            ax.fill(rot[:, 0] + o["px"][0], rot[:, 1] + o["py"][0], color="0.4", alpha=0.6)
            ax.plot(rot[:, 0] + o["px"][0], rot[:, 1] + o["py"][0], color="0.1", lw=0.8, zorder=2.2)
    # What the MAV knew, over the truth: run 1's static map.
    final, earlier = static_map_cells(runs[0])
    draw_cells(ax, earlier, "0.9", "static map: cells dropped before the end (run 1)")
    draw_cells(ax, final, "0.75", f"static map at the end of run 1 ({len(final)} cells)")
    for i, run in enumerate(runs):
        tr = read_csv(os.path.join(run, "trajectory.csv"))
        ax.plot(tr["px"], tr["py"], color="tab:blue", lw=0.8, alpha=max(0.15, 1.0 / max(1, len(runs)) ** 0.5),
                label="MAV paths" if i == 0 else None)
        ax.plot(tr["px"][0], tr["py"][0], "go", ms=8, label="start" if i == 0 else None)
        ax.plot(tr["px"][-1], tr["py"][-1], "kx", ms=6, label="end of run" if i == 0 else None)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    walls = "" if "known_workspace" not in summary else (
        ", walls known" if summary["known_workspace"] else ", walls unknown")
    ax.set_title(f"{summary.get('scenario', '')}: top view, {len(runs)} runs{walls}\n"
                 "(dark grey, outlined: true static obstacles; light grey: the MAV's static map)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    save(fig, path)


def separation_over_time(runs, radius, summary, path):
    fig, ax = plt.subplots(figsize=(10, 5))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    labelled = set()
    for run in runs:
        truth = obstacle_tracks(read_csv(os.path.join(run, "obstacles_truth.csv")))
        for oid, o in truth.items():
            name = ("walker" if int(o["kind"][0]) == KIND_WALKER else "static") + f" {oid}"
            ax.plot(o["t_s"], o["separation_m"], color=colours[oid % len(colours)], lw=0.8, alpha=0.6,
                    label=name if oid not in labelled else None)
            labelled.add(oid)
    ax.axhline(radius, color="red", lw=1.5, label=f"MAV radius {radius:.1f} m (collision below)")
    ax.set_ylim(bottom=0)
    distance_axes(ax, "time (s)", "distance MAV centre to obstacle surface (m)",
                  f"{summary.get('scenario', '')}: distance to each obstacle, {len(runs)} runs (cf. paper Fig. 5a)")
    save(fig, path)


def separation_histogram(runs, radius, summary, path):
    values = []
    for run in runs:
        values.extend(read_csv(os.path.join(run, "obstacles_truth.csv"))["separation_m"])
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.hist(values, bins=60, color="tab:blue", alpha=0.8)
    ax.axvline(radius, color="red", lw=1.5, label=f"MAV radius {radius:.1f} m")
    distance_axes(ax, "distance MAV centre to obstacle surface (m)", "samples (60 Hz, all obstacles and runs)",
                  f"{summary.get('scenario', '')}: histogram of all distances (cf. Fig. 5b); "
                  f"min {summary.get('min_separation_m') or float('nan'):.2f} m")
    save(fig, path)


def runtimes(runs, summary, path):
    depth, mpc = [], []
    for run in runs:
        t = read_csv(os.path.join(run, "timing.csv"))
        for call, us in zip(t["call"], t["duration_us"]):
            (depth if call == "depth" else mpc).append(us / 1000.0)
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.boxplot([depth, mpc], labels=["detection + tracking\n(on_depth, per frame)", "MPC\n(on_control, per step)"],
               whis=(1, 99), showfliers=False)
    ax.set_ylabel("runtime (ms)")
    ax.set_title("runtimes on this machine (whiskers: 1st-99th percentile) (cf. Fig. 5c)")
    ax.grid(True, axis="y", alpha=0.3)
    save(fig, path)


def tracking_error(runs, summary, path):
    fig, (ax_p, ax_v) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    for run in runs:
        truth = read_csv(os.path.join(run, "obstacles_truth.csv"))
        tracks = read_csv(os.path.join(run, "tracks.csv"))
        if not tracks or not tracks.get("t_s"):
            continue
        walkers = {}
        for i, t in enumerate(truth["t_s"]):
            if int(truth["kind"][i]) == KIND_WALKER:
                walkers.setdefault(t, []).append(
                    (np.array([truth["px"][i], truth["py"][i], truth["pz"][i]]),
                     np.array([truth["vx"][i], truth["vy"][i], truth["vz"][i]]),
                     max(truth["ex"][i], truth["ey"][i], truth["ez"][i])))
        ts, ep, ev = [], [], []
        for i, t in enumerate(tracks["t_s"]):
            if int(tracks["confirmed"][i]) != 1 or t not in walkers:
                continue
            p = np.array([tracks["px"][i], tracks["py"][i], tracks["pz"][i]])
            v = np.array([tracks["vx"][i], tracks["vy"][i], tracks["vz"][i]])
            best = min(walkers[t], key=lambda w: np.linalg.norm(w[0] - p))
            if np.linalg.norm(best[0] - p) > best[2] + 0.5:
                continue  # not this walker's track
            ts.append(t)
            ep.append(np.linalg.norm(best[0] - p))
            ev.append(np.linalg.norm(best[1] - v))
        ax_p.plot(ts, ep, ".", ms=1.5, alpha=0.4, color="tab:blue")
        ax_v.plot(ts, ev, ".", ms=1.5, alpha=0.4, color="tab:orange")
    ax_p.axhline(0.2, color="red", lw=1, label="target RMSE 0.2 m")
    ax_v.axhline(0.35, color="red", lw=1, label="target RMSE 0.35 m/s")
    ax_p.set_ylabel("position error (m)")
    ax_v.set_ylabel("velocity error (m/s)")
    ax_v.set_xlabel("time (s)")
    ax_p.set_title(f"tracking error of confirmed tracks against the nearest walker "
                   f"(RMSE {summary.get('track_pos_rmse_m') or float('nan'):.3f} m, "
                   f"{summary.get('track_vel_rmse_mps') or float('nan'):.3f} m/s)")
    for ax in (ax_p, ax_v):
        ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    save(fig, path)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out_dir = argv[1]
    summary_path = os.path.join(out_dir, "summary.json")
    if not os.path.exists(summary_path):
        print(f"report.py: {summary_path}: missing (run dodge-sim first)", file=sys.stderr)
        return 2
    with open(summary_path) as f:
        summary = json.load(f)
    runs = runs_of(out_dir)
    if not runs:
        print(f"report.py: {out_dir}: no run-* directories", file=sys.stderr)
        return 2
    radius = float(summary.get("mav_radius_m") or 0.4)
    partial = os.path.join(out_dir, "report.partial")
    shutil.rmtree(partial, ignore_errors=True)
    os.makedirs(partial)
    top_view(runs, radius, summary, os.path.join(partial, "top_view.png"))
    separation_over_time(runs, radius, summary, os.path.join(partial, "separation.png"))
    separation_histogram(runs, radius, summary, os.path.join(partial, "separation_hist.png"))
    runtimes(runs, summary, os.path.join(partial, "runtimes.png"))
    tracking_error(runs, summary, os.path.join(partial, "tracking_error.png"))
    final = os.path.join(out_dir, "report")
    shutil.rmtree(final, ignore_errors=True)
    os.rename(partial, final)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
