#!/usr/bin/env python3
"""Misread-position variants of shared recordings (issue 32): each TUM T_world_cam file rewritten
with its position as the translation of T_cam_world (t = -R_cam_world c), x1000 and x0.001, run
through `camimu calibrate` as if they were the camera centre in metres. Prints case, exit code,
status, step2.fit ratio and bound, and the diagnosis.

Usage: python3 tools/any_rig/misread_variants.py --work /tmp/misread [--camimu BIN]
The phone's TUM file comes from tools/any_rig/cases.py's preparation (its --work; prepared here
too when absent).
"""
import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import cases  # noqa: E402


def quat_rotate_conj(q, p):
    """R(q)^T p for q = (x, y, z, w)."""
    x, y, z, w = q
    # R^T p = rotation by the conjugate quaternion.
    x, y, z = -x, -y, -z
    tx = 2 * (y * p[2] - z * p[1])
    ty = 2 * (z * p[0] - x * p[2])
    tz = 2 * (x * p[1] - y * p[0])
    return [p[0] + w * tx + (y * tz - z * ty), p[1] + w * ty + (z * tx - x * tz), p[2] + w * tz + (x * ty - y * tx)]


def write_variant(src, dst, kind):
    out = []
    with open(src, "r", encoding="utf-8") as f:
        for line in f:
            if not line.strip() or line.startswith("#"):
                continue
            v = line.split()
            p = [float(a) for a in v[1:4]]
            q = [float(a) for a in v[4:8]]
            if kind == "t_cam_world":
                p = [-a for a in quat_rotate_conj(q, p)]
            elif kind == "x1000":
                p = [1000 * a for a in p]
            elif kind == "x0.001":
                p = [1e-3 * a for a in p]
            out.append(" ".join([v[0]] + ["%.9f" % a for a in p] + v[4:8]))
    with open(dst, "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", default="/tmp/misread")
    ap.add_argument("--camimu", default=cases.DEFAULT_CAMIMU)
    ap.add_argument("--only", default="")
    a = ap.parse_args()
    D = cases.DEFAULT_DATA
    os.makedirs(a.work, exist_ok=True)
    phone_imu, phone_traj = cases.prep_phone(D, a.work, "D1")
    recs = [
        ("mh01", os.path.join(D, "euroc", "MH_01_easy", "mav0", "imu0", "data.csv"),
         os.path.join(D, "euroc", "MH_01_easy", "cam0_groundtruth.tum"), []),
        ("tumvi_room1", os.path.join(D, "tumvi", "room1", "imu0.csv"), os.path.join(D, "tumvi", "room1", "cam0_gt.tum"),
         []),
        ("phone_D1", phone_imu, phone_traj, ["--scale", "free"]),
    ]
    for rec, imu, traj, extra in recs:
        for kind in ("as_given", "t_cam_world", "x1000", "x0.001"):
            name = rec + "_" + kind
            if a.only and a.only not in name:
                continue
            path = os.path.join(a.work, name + ".tum")
            if kind == "as_given":
                path = traj
            else:
                write_variant(traj, path, kind)
            out = os.path.join(a.work, "out", name)
            cmd = [a.camimu, "calibrate", "--imu", imu, "--trajectory", path, "--trajectory-format", "tum",
                   "--output-dir", out, "--no-report", "--allow-degenerate"] + extra
            p = subprocess.run(cmd, capture_output=True, text=True)
            res = {}
            y = os.path.join(out, "calibration.yaml")
            ratio = bound = "-"
            diag = ""
            if os.path.exists(y):
                text = open(y, encoding="utf-8").read()
                for line in text.splitlines():
                    s = line.strip()
                    if s.startswith("ratio:"):
                        ratio = s.split()[1]
                    elif s.startswith("bound:"):
                        bound = s.split()[1]
                    elif s.startswith("status:") and "status" not in res:
                        res["status"] = s.split()[1]
                    elif s.startswith("diagnosis:"):
                        diag = s[len("diagnosis:"):].strip()[:300]
            print("%-24s rc %d status %-10s ratio %-10s bound %-8s %s" %
                  (name, p.returncode, res.get("status", "-"), ratio, bound, diag), flush=True)
            if p.returncode != 0 and not diag:
                lines = [l for l in p.stderr.splitlines() if "step 2 does not fit" in l or "error:" in l]
                for l in lines:
                    print("    " + l[:1500], flush=True)


if __name__ == "__main__":
    main()
