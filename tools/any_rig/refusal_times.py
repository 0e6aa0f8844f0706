#!/usr/bin/env python3
"""Refusal times on the shared TUM-VI room1 recording (issues 29 and 30): the four misread
variants of the mocap camera poses and IMU (quaternion w-first, gyro in deg/s, the poses
inverted to T_cam_world, gyro and accelerometer columns swapped), timed against the good run and
`camimu inspect` on the good files. Whole-process wall time, median of --repeat runs, interleaved
run by run; each line: case, exit code, median s, the runs, peak RSS MiB (/usr/bin/time -v), and
the median over the good run's. `make bench` runs it after camimu_bench.

Usage: python3 tools/any_rig/refusal_times.py --work /tmp/refusal [--camimu BIN] [--base BIN] [--repeat 3]
       [--only good,w_first,degps,inverted,swapped,inspect,inspect_guess]
--base: a second binary (e.g. the last release), run interleaved with --camimu run by run; each
line then shows both medians and their ratio.
"""
import argparse
import math
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import cases  # noqa: E402


def quat_conj_rotate(q, p):
    """R(q)^T p for q = (x, y, z, w)."""
    x, y, z, w = -q[0], -q[1], -q[2], q[3]
    tx = 2 * (y * p[2] - z * p[1])
    ty = 2 * (z * p[0] - x * p[2])
    tz = 2 * (x * p[1] - y * p[0])
    return [p[0] + w * tx + (y * tz - z * ty), p[1] + w * ty + (z * tx - x * tz), p[2] + w * tz + (x * ty - y * tx)]


def write_poses(src, dst, kind):
    out = []
    for line in open(src, encoding="utf-8"):
        if not line.strip() or line.startswith("#"):
            continue
        v = line.split()
        p = [float(a) for a in v[1:4]]
        q = [float(a) for a in v[4:8]]
        if kind == "w_first":
            q = [q[3], q[0], q[1], q[2]]
        elif kind == "inverted":  # T_cam_world: R^T, -R^T c
            p = [-a for a in quat_conj_rotate(q, p)]
            q = [-q[0], -q[1], -q[2], q[3]]
        out.append(" ".join([v[0]] + ["%.9f" % a for a in p] + ["%.9f" % a for a in q]))
    open(dst, "w", encoding="utf-8").write("\n".join(out) + "\n")


def write_imu(src, dst, kind):
    out = []
    for line in open(src, encoding="utf-8"):
        if line.startswith("#"):
            out.append(line.rstrip("\n"))
            continue
        v = line.strip().split(",")
        if len(v) != 7:
            continue
        g, a = v[1:4], v[4:7]
        if kind == "degps":
            g = ["%.10f" % (float(x) * 180 / math.pi) for x in g]
        elif kind == "swapped":
            g, a = a, g
        out.append(",".join([v[0]] + g + a))
    open(dst, "w", encoding="utf-8").write("\n".join(out) + "\n")


def timed(cmd):
    p = subprocess.run(["/usr/bin/time", "-v"] + cmd, capture_output=True, text=True)
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", p.stderr).group(1)
    parts = [float(x) for x in wall.split(":")]
    s = sum(x * 60**(len(parts) - 1 - i) for i, x in enumerate(parts))
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr).group(1)) / 1024
    return p.returncode, s, rss, p.stdout, p.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", default="/tmp/refusal")
    ap.add_argument("--camimu", default=cases.DEFAULT_CAMIMU)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", default="")
    ap.add_argument("--base", default="")
    ap.add_argument("--data", default=cases.DEFAULT_DATA, help="the shared data dir (default %(default)s)")
    a = ap.parse_args()
    room = os.path.join(a.data, "tumvi", "room1")
    imu, traj = os.path.join(room, "imu0.csv"), os.path.join(room, "cam0_gt.tum")
    if not (os.path.exists(imu) and os.path.exists(traj)):
        print("refusal_times: skipped, no TUM-VI room1 under %s" % a.data)
        return
    os.makedirs(a.work, exist_ok=True)
    runs = []
    for kind in ("good", "w_first", "degps", "inverted", "swapped", "inspect", "inspect_guess"):
        if a.only and kind not in a.only.split(","):
            continue
        i, t = imu, traj
        if kind in ("w_first", "inverted"):
            t = os.path.join(a.work, kind + ".tum")
            write_poses(traj, t, kind)
        elif kind in ("degps", "swapped"):
            i = os.path.join(a.work, kind + ".csv")
            write_imu(imu, i, kind)
        if kind == "inspect":
            cmd = ["BIN", "inspect", "--imu", i, "--trajectory", t, "--trajectory-format", "tum"]
        elif kind == "inspect_guess":  # the layouts guessed
            cmd = ["BIN", "inspect", "--imu", i, "--trajectory", t]
        else:
            cmd = ["BIN", "calibrate", "-q", "--no-report", "--imu", i, "--trajectory", t, "--trajectory-format",
                   "tum", "--output-dir", os.path.join(a.work, "out", kind)]
        runs.append((kind, cmd))
    bins = [a.camimu] + ([a.base] if a.base else [])
    results = {(k, b): [] for k, _ in runs for b in bins}
    for _ in range(a.repeat):  # interleaved, run by run and binary by binary
        for kind, cmd in runs:
            for b in bins:
                results[(kind, b)].append(timed([b if x == "BIN" else x for x in cmd]))
    good = results.get(("good", a.camimu))
    good_s = statistics.median(x[1] for x in good) if good else None
    for kind, _ in runs:
        line = "%-9s" % kind
        medians = []
        for b in bins:
            r = results[(kind, b)]
            walls = [x[1] for x in r]
            medians.append(statistics.median(walls))
            line += "  rc %s median %6.2f s (runs %s, peak %4.0f MiB)" % (",".join(sorted({str(x[0]) for x in r})),
                                                                        medians[-1], " ".join("%.2f" % w for w in walls),
                                                                        max(x[2] for x in r))
        if len(medians) == 2:
            line += "  camimu/base %.2f" % (medians[0] / medians[1])
        if kind != "good" and good_s:  # issue 30: a refusal <= 2x the good run
            line += "  /good %.2fx" % (medians[0] / good_s)
        print(line, flush=True)


if __name__ == "__main__":
    main()
