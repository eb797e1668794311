#!/usr/bin/env python3
"""Where the tracking error of a dodge-sim batch comes from.

    python3 harness/tools/track_error_breakdown.py OUT_DIR [--coast]

Reads every OUT_DIR/run-*/{tracks,obstacles_truth,trajectory}.csv and re-scores the confirmed
tracks as the harness does (harness/README.md, summary.json): a confirmed track within 0.5 m of
a walker's surface (this script: the walker's exact ellipsoid, axisymmetric semi-axes) is
matched, per frame, to the walker whose centre is nearest; updated tracks (matched by a
detection in that frame: tracks.csv status "confirmed", or a coasting track's re-acquisition
frame) by default, coasting ones with --coast. Then it splits the squared velocity and position
errors by track age, walker state (standing / walking / time since the walker's last velocity
change), range from the MAV, error direction (along / across the walker's path, vertical) and
run, so that a fix can be aimed at the samples that carry the error.

Only the Python standard library (the harness' machines have no numpy). A track row whose
status is "coasting" but which was matched in that frame is counted as coasting here (tracks.csv
has no matched flag), so --coast and the default differ from summary.json by those few frames.
"""
import csv
import glob
import math
import os
import sys
from collections import defaultdict

MATCH_GATE_M = 0.5
IMAGE_W, IMAGE_H, BORDER_PX = 848, 480, 1  # the scenarios' D435 and the detector's margin
FAR_LIMIT_M = 5.0  # DetectorParams::far_m


def ellipse_distance(r, z, a, c):
    """Distance from (r, z), r >= 0, outside the ellipse (r/a)^2 + (z/c)^2 = 1, to it."""
    z = abs(z)
    if (r / a) ** 2 + (z / c) ** 2 <= 1.0:
        return -1.0  # inside: within any gate
    # Closest point (a cos t, c sin t) by bisection on the normal condition (Eberly).
    lo, hi = 0.0, math.pi / 2
    def g(t):
        return (a * a - c * c) * math.cos(t) * math.sin(t) - r * a * math.sin(t) + z * c * math.cos(t)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if g(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    t = 0.5 * (lo + hi)
    return math.hypot(r - a * math.cos(t), z - c * math.sin(t))


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header = rows[0]
    return header, rows[1:]


class Stat:
    def __init__(self):
        self.n = 0
        self.sv = 0.0
        self.sp = 0.0

    def add(self, ev2, ep2):
        self.n += 1
        self.sv += ev2
        self.sp += ep2


def load_run(run_dir, coast):
    h, rows = read_csv(os.path.join(run_dir, "obstacles_truth.csv"))
    ix = {k: i for i, k in enumerate(h)}
    truth = defaultdict(list)  # t -> walkers
    walker_hist = defaultdict(list)  # id -> [(t, vx, vy)]
    for r in rows:
        if int(float(r[ix["kind"]])) != 2:
            continue
        t = float(r[ix["t_s"]])
        w = dict(id=int(float(r[ix["id"]])), p=(float(r[ix["px"]]), float(r[ix["py"]]), float(r[ix["pz"]])),
                 v=(float(r[ix["vx"]]), float(r[ix["vy"]]), float(r[ix["vz"]])),
                 e=(float(r[ix["ex"]]), float(r[ix["ey"]]), float(r[ix["ez"]])))
        truth[round(t, 6)].append(w)
        walker_hist[w["id"]].append((t, w["v"]))
    # Time of each walker's latest velocity change (start, reversal) at or before t.
    changes = {}
    for wid, hist in walker_hist.items():
        ch = [-1e9]
        for (t0, v0), (t1, v1) in zip(hist, hist[1:]):
            if math.dist(v0, v1) > 0.5:
                ch.append(t1)
        changes[wid] = ch
    h, rows = read_csv(os.path.join(run_dir, "trajectory.csv"))
    traj = [(float(r[0]), (float(r[1]), float(r[2]), float(r[3]))) for r in rows]
    # Detections per frame, with how their box is cut (the image border, the far range limit).
    h, rows = read_csv(os.path.join(run_dir, "detections.csv"))
    dx_ = {k: i for i, k in enumerate(h)}
    dets = defaultdict(list)
    for r in rows:
        if int(float(r[dx_["structure"]])) == 1:
            continue
        ul, ur = int(float(r[dx_["u_left"]])), int(float(r[dx_["u_right"]]))
        vt, vb = int(float(r[dx_["v_top"]])), int(float(r[dx_["v_bottom"]]))
        depth, l = float(r[dx_["depth_m"]]), float(r[dx_["l"]])
        side = ul <= BORDER_PX or ur >= IMAGE_W - 1 - BORDER_PX
        tb = vt <= BORDER_PX or vb >= IMAGE_H - 1 - BORDER_PX
        far = depth + 0.5 * l >= FAR_LIMIT_M - 0.05
        cut = "side" if side else "far" if far else "top/bottom" if tb else "uncut"
        if side and far:
            cut = "side+far"
        dets[round(float(r[dx_["t_s"]]), 6)].append(
            ((float(r[dx_["px"]]), float(r[dx_["py"]]), float(r[dx_["pz"]])), cut))
    h, rows = read_csv(os.path.join(run_dir, "tracks.csv"))
    ix = {k: i for i, k in enumerate(h)}
    born = {}
    samples = []
    ti = 0
    for r in rows:
        t = float(r[ix["t_s"]])
        tid = int(float(r[ix["id"]]))
        born.setdefault(tid, t)
        if int(float(r[ix["confirmed"]])) != 1:
            continue
        status = r[ix["status"]]
        if (status == "coasting") != coast:
            continue
        p = (float(r[ix["px"]]), float(r[ix["py"]]), float(r[ix["pz"]]))
        v = (float(r[ix["vx"]]), float(r[ix["vy"]]), float(r[ix["vz"]]))
        walkers = truth.get(round(t, 6), [])
        best, bd = None, 1e9
        for w in walkers:
            d = math.dist(w["p"], p)
            if d < bd:
                best, bd = w, d
        if best is None:
            continue
        dx = [p[k] - best["p"][k] for k in range(3)]
        sep = ellipse_distance(math.hypot(dx[0], dx[1]), dx[2], best["e"][0], best["e"][2])
        if sep > MATCH_GATE_M:
            continue
        while ti + 1 < len(traj) and traj[ti + 1][0] <= t + 1e-9:
            ti += 1
        mav = traj[ti][1]
        ev = [v[k] - best["v"][k] for k in range(3)]
        wv = best["v"]
        speed = math.hypot(wv[0], wv[1])
        since = t - max(c for c in changes[best["id"]] if c <= t + 1e-9)
        cut, cd = "no detection", 1.0
        for dp, c in dets.get(round(t, 6), []):
            if math.dist(dp, p) < cd:
                cut, cd = c, math.dist(dp, p)
        samples.append(dict(cut=cut, t=t, id=tid, age=t - born[tid], walker=best["id"], ev=ev, ep=dx,
                            wv=wv, speed=speed, since=since, sx=float(r[ix["sigma_vx"]]),
                            rng=math.dist(mav, best["p"]), v=v, sigma_vx=float(r[ix["sigma_vx"]]),
                            sigma_vy=float(r[ix["sigma_vy"]])))
    return samples


def main():
    out = sys.argv[1]
    coast = "--coast" in sys.argv
    runs = sorted(glob.glob(os.path.join(out, "run-*")), key=lambda s: int(s.split("-")[-1]))
    groups = defaultdict(lambda: defaultdict(Stat))
    total = Stat()
    all_ev2 = []
    along = across = vert = 0.0
    for run_dir in runs:
        seed = int(run_dir.split("-")[-1])
        for s in load_run(run_dir, coast):
            ev2 = sum(e * e for e in s["ev"])
            ep2 = sum(e * e for e in s["ep"])
            total.add(ev2, ep2)
            all_ev2.append(ev2)
            a = s["age"]
            groups["age"][("<0.15" if a < 0.15 else "0.15-0.3" if a < 0.3 else "0.3-0.6" if a < 0.6
                           else "0.6-1" if a < 1.0 else "1-2" if a < 2.0 else ">2")].add(ev2, ep2)
            groups["walker state"]["standing" if s["speed"] < 0.1 else "walking"].add(ev2, ep2)
            sc = s["since"]
            groups["since walker v change"][("<0.25" if sc < 0.25 else "0.25-0.5" if sc < 0.5 else
                                             "0.5-1" if sc < 1 else "1-2" if sc < 2 else ">2")].add(ev2, ep2)
            r = s["rng"]
            groups["range to MAV"][("<1.5" if r < 1.5 else "1.5-3" if r < 3 else "3-4.5" if r < 4.5
                                    else ">4.5")].add(ev2, ep2)
            groups["nearest detection's cut"][s["cut"]].add(ev2, ep2)
            groups["walker id"][s["walker"]].add(ev2, ep2)
            groups["run"][seed].add(ev2, ep2)
            # Error along the walker's path direction (or x when standing) and across it.
            wv = s["wv"]
            if s["speed"] > 0.1:
                ux, uy = wv[0] / s["speed"], wv[1] / s["speed"]
            else:
                ux, uy = 0.0, 1.0  # lab/corridor crossing walkers walk along y
            ea = s["ev"][0] * ux + s["ev"][1] * uy
            ec = -s["ev"][0] * uy + s["ev"][1] * ux
            along += ea * ea
            across += ec * ec
            vert += s["ev"][2] ** 2
            sig = math.hypot(s["sigma_vx"], s["sigma_vy"])
            groups["track sigma_v"][("<0.3" if sig < 0.3 else "0.3-0.5" if sig < 0.5 else "0.5-0.8"
                                     if sig < 0.8 else ">0.8")].add(ev2, ep2)
    if total.n == 0:
        print("no samples")
        return
    print(f"{'updated' if not coast else 'coasting'} samples {total.n}: vel RMSE "
          f"{math.sqrt(total.sv / total.n):.3f} m/s, pos RMSE {math.sqrt(total.sp / total.n):.3f} m")
    all_ev2.sort()
    med = math.sqrt(all_ev2[len(all_ev2) // 2])
    top = all_ev2[int(0.9 * len(all_ev2)):]
    print(f"median |ev| {med:.3f}; worst 10 % carry {100 * sum(top) / total.sv:.0f} % of sum ev^2")
    print(f"ev^2 split: along path {100 * along / total.sv:.0f} %, across {100 * across / total.sv:.0f} %, "
          f"vertical {100 * vert / total.sv:.0f} %")
    for name, g in groups.items():
        keys = sorted(g.keys(), key=lambda k: (str(type(k)), float(str(k).lstrip("<>").split("-")[0]) if str(k).lstrip("<>").split("-")[0].replace(".", "").isdigit() else 0.0, str(k)))
        if name == "run":
            worst = sorted(g.items(), key=lambda kv: -kv[1].sv)[:8]
            print("worst runs by sum ev^2: " + ", ".join(
                f"{k} ({100 * st.sv / total.sv:.1f} %, {math.sqrt(st.sv / st.n):.2f})" for k, st in worst))
            continue
        print(f"-- {name}")
        for k in keys:
            st = g[k]
            print(f"   {str(k):>10}: {100 * st.n / total.n:5.1f} % samples, {100 * st.sv / total.sv:5.1f} % ev^2, "
                  f"vel {math.sqrt(st.sv / st.n):.3f} m/s, {100 * st.sp / total.sp:5.1f} % ep^2, pos {math.sqrt(st.sp / st.n):.3f} m")


if __name__ == "__main__":
    main()
