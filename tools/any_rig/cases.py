#!/usr/bin/env python3
"""Measurement harness: prepares inputs for and runs a list of `camimu calibrate` cases against
real data (/work/shared/data) and simulations, then prints one table row per case.

Pure Python 3, standard library only (PyYAML is used for parsing when importable, otherwise a
small line-based parser that reads only the keys needed here).

Usage:
  python3 tools/any_rig/cases.py                      # every case
  python3 tools/any_rig/cases.py --only phone         # cases whose name contains 'phone'
  python3 tools/any_rig/cases.py --camimu PATH --jobs 1 --list

Inputs are prepared once (cached: skipped when the files exist) under --work (/tmp/any_rig);
the preparation is deterministic. Each run writes to WORK/out/<case>/ (removed before the run).
The script exits 0 even when camimu fails a case; failures are reported in the table.

Columns:
  rc        camimu exit code (0 ok, 2 input error, 3 untrustworthy, 4 gate failed, T timeout)
  status    `status` of calibration.yaml (or of the stdout summary when nothing was written)
  wall      wall time of the calibrate run [s]
  rot       rotation error angle(R_truth^T R_est) [deg]; rsig = |sigma.rotation_deg| [deg];
            r/s = rot / rsig
  dt        estimated clock_offset_s + time_offset_s [ms]; dterr = dt - truth [ms];
            dtsig = sigma.time_offset_s [ms]; d/s = |dterr| / dtsig
  perr      |p_est - p_truth| [mm]; psig = |sigma.translation_m| [mm];
            p/s = max_i |err_i| / sigma_i (per axis)
  scerr     (scale_est - scale_truth) / scale_truth [%]; scsig = sigma.scale / scale_truth [%];
            sc/s = |scerr| / scsig
  src       y = values from calibration.yaml, o = from the stdout summary (6-decimal matrix, 3-digit
            sigmas; used when camimu wrote nothing, e.g. exit 3)
A '-' is a missing value (not estimated, sigma null, or no truth). Truth marked '~' is approximate.
"""

import argparse
import concurrent.futures
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import time

try:
    import yaml as _yaml  # PyYAML, optional
except Exception:  # pragma: no cover
    _yaml = None

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DEFAULT_CAMIMU = os.path.join(REPO, "build", "app", "camimu")
DEFAULT_DATA = "/work/shared/data"
DEFAULT_WORK = "/tmp/any_rig"

I3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
# EuRoC cam0 T_BS = T_imu_cam0 (SOURCES.md, "Ground-truth calibration values").
EUROC_CAM0_R = [[0.0148655429818, -0.999880929698, 0.00414029679422],
                [0.999557249008, 0.0149672133247, 0.025715529948],
                [-0.0257744366974, 0.00375618835797, 0.999660727178]]
EUROC_CAM0_P = [-0.0216401454975, -0.064676986768, 0.00981073058949]
PHONE_R_APPROX = [[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]


# ----------------------------------------------------------------------------- small linear algebra

def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def rot_angle_deg(r_truth, r_est):
    """Angle of R_truth^T R_est, numerically stable for small angles (atan2 form)."""
    d = matmul(transpose(r_truth), r_est)
    tr = d[0][0] + d[1][1] + d[2][2]
    vx = d[2][1] - d[1][2]
    vy = d[0][2] - d[2][0]
    vz = d[1][0] - d[0][1]
    s = 0.5 * math.sqrt(vx * vx + vy * vy + vz * vz)
    c = 0.5 * (tr - 1.0)
    return math.degrees(math.atan2(s, c))


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def num(x):
    """float or None (null, '~', .nan, strings that are not numbers)."""
    if x is None:
        return None
    if isinstance(x, bool):
        return None
    if isinstance(x, (int, float)):
        v = float(x)
    else:
        s = str(x).strip()
        if s in ("", "~", "null", "Null", "NULL"):
            return None
        s = {".nan": "nan", ".inf": "inf", "-.inf": "-inf", "+.inf": "inf"}.get(s.lower(), s)
        try:
            v = float(s)
        except ValueError:
            return None
    return None if math.isnan(v) else v


def vec3(x):
    if not isinstance(x, (list, tuple)) or len(x) != 3:
        return None
    v = [num(e) for e in x]
    return None if any(e is None for e in v) else v


# ----------------------------------------------------------------------------- result parsing

def _split_top(s):
    """Splits a flow-list body at top-level commas (nested [..] kept together)."""
    parts, depth, cur = [], 0, ""
    for ch in s:
        if ch == "[":
            depth += 1
        elif ch == "]":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    parts.append(cur)
    return parts


def _scalar(s):
    s = s.strip()
    if s.startswith("[") and s.endswith("]"):
        inner = s[1:-1].strip()
        return [_scalar(e) for e in _split_top(inner)] if inner else []
    if len(s) >= 2 and s[0] == s[-1] and s[0] in "'\"":
        return s[1:-1]
    v = num(s)
    if v is not None:
        return v
    return None if s in ("~", "null", "") else s


def _strip_comment(s):
    # values read here (numbers, flow lists of numbers, bare words) never contain '#'
    i = s.find(" #")
    return s[:i] if i >= 0 else s


def mini_yaml(text):
    """Reads only what this harness needs from calibration.yaml / truth.yaml: top-level scalars and
    flow lists, top-level block lists of flow lists (T_imu_cam), and one level of nested maps
    (sigma: ..., simulation: ...) with scalar / flow-list values."""
    out = {}
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        i += 1
        if not line.strip() or line.lstrip().startswith("#") or line[0] in " -":
            continue
        m = re.match(r"^([A-Za-z0-9_]+):(.*)$", line)
        if not m:
            continue
        key, rest = m.group(1), _strip_comment(m.group(2)).strip()
        if rest:
            out[key] = _scalar(rest)
            continue
        # block value: a list ("- ...") or a map ("  key: ...")
        items, sub = [], {}
        while i < len(lines) and (not lines[i].strip() or lines[i][0] in " -"):
            l2 = lines[i]
            i += 1
            st = l2.strip()
            if not st or st.startswith("#"):
                continue
            if l2.startswith("-") or (st.startswith("- ") and not sub and l2.index("-") <= 2):
                items.append(_scalar(_strip_comment(st[1:])))
                continue
            m2 = re.match(r"^  ([A-Za-z0-9_]+):(.*)$", l2)
            if m2:
                v = _strip_comment(m2.group(2)).strip()
                sub[m2.group(1)] = _scalar(v) if v else None
        out[key] = items if items else (sub if sub else None)
    return out


def load_yaml(path):
    with open(path, "r", encoding="utf-8", errors="replace") as f:
        text = f.read()
    if _yaml is not None:
        try:
            d = _yaml.safe_load(text)
            if isinstance(d, dict):
                return d
        except Exception:
            pass
    return mini_yaml(text)


def extract(d):
    """Normalised result dict from a parsed calibration.yaml / truth.yaml."""
    r = {"status": d.get("status"), "estimate": d.get("estimate"), "src": "y"}
    T = d.get("T_imu_cam")
    R = None
    if isinstance(T, list) and len(T) >= 3:
        try:
            R = [[float(T[i][j]) for j in range(3)] for i in range(3)]
        except (TypeError, ValueError, IndexError):
            R = None
    r["R"] = R
    r["p"] = vec3(d.get("p_imu_cam_m"))
    dt = num(d.get("time_offset_s"))
    co = num(d.get("clock_offset_s")) or 0.0
    r["dt"] = None if dt is None else dt + co
    r["scale"] = num(d.get("scale"))
    r["scale_mode"] = d.get("scale_mode")
    s = d.get("sigma") if isinstance(d.get("sigma"), dict) else {}
    r["sig_rot_deg"] = vec3(s.get("rotation_deg"))
    r["sig_p_m"] = vec3(s.get("translation_m"))
    r["sig_dt_s"] = num(s.get("time_offset_s"))
    r["sig_scale"] = num(s.get("scale"))
    return r


_F = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?nan|[-+]?inf"


def _floats(s):
    return [float(x) for x in re.findall(_F, s)]


def parse_stdout(text):
    """Fallback: the summary camimu prints on stdout (used when calibration.yaml was not written)."""
    lines = text.splitlines()
    r = {"status": None, "estimate": None, "R": None, "p": None, "dt": None, "scale": None,
         "scale_mode": None, "sig_rot_deg": None, "sig_p_m": None, "sig_dt_s": None,
         "sig_scale": None, "src": "o"}
    found = False
    clock = 0.0
    for k, line in enumerate(lines):
        m = re.search(r"camimu calibrate: status (\S+) \(([^)]*)\)", line)
        if m:
            r["status"], r["estimate"] = m.group(1), m.group(2)
            found = True
        if "T_imu_cam (" in line and k + 3 < len(lines):
            try:
                R = [_floats(lines[k + 1 + i].strip().strip("[]"))[:3] for i in range(3)]
                if all(len(row) == 3 for row in R):
                    r["R"] = R
            except ValueError:
                pass
        m = re.match(r"\s*rotation sigma \[deg\]:\s*(.*)$", line)
        if m and "not determined" not in m.group(1):
            v = _floats(m.group(1))
            r["sig_rot_deg"] = v if len(v) == 3 else None
        m = re.match(r"\s*p_imu_cam \[mm\]:\s*\[([^\]]*)\]\s*sigma \[mm\]:\s*(.*)$", line)
        if m:
            v = _floats(m.group(1))
            r["p"] = [x / 1e3 for x in v] if len(v) == 3 else None
            if "not determined" not in m.group(2):
                s = _floats(m.group(2))
                r["sig_p_m"] = [x / 1e3 for x in s] if len(s) == 3 else None
        m = re.match(r"\s*time_offset_s:\s*(" + _F + r").*?sigma:\s*(.*)$", line)
        if m:
            r["dt"] = float(m.group(1))
            if "not determined" not in m.group(2):
                s = _floats(m.group(2))
                r["sig_dt_s"] = s[0] if s else None
        m = re.match(r"\s*clock_offset_s:\s*(" + _F + ")", line)
        if m:
            clock = float(m.group(1))
        m = re.match(r"\s*scale:\s*(" + _F + r")\s*sigma:\s*(.*)$", line)
        if m:
            r["scale"] = float(m.group(1))
            r["scale_mode"] = "free"
            if "not determined" not in m.group(2):
                s = _floats(m.group(2))
                r["sig_scale"] = s[0] if s else None
    if not found:
        return None
    if r["dt"] is not None:
        r["dt"] += clock
    for k in ("sig_rot_deg", "sig_p_m"):
        if r[k] is not None and any(math.isnan(x) for x in r[k]):
            r[k] = None
    for k in ("sig_dt_s", "sig_scale"):
        if r[k] is not None and math.isnan(r[k]):
            r[k] = None
    return r


# ----------------------------------------------------------------------------- input preparation

def _atomic_write(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)
    os.replace(tmp, path)


def _ns_to_s(ns_str):
    ns = int(ns_str)
    sign = "-" if ns < 0 else ""
    ns = abs(ns)
    return "%s%d.%09d" % (sign, ns // 1000000000, ns % 1000000000)


def _neg(s):
    """Exact negation of a decimal string."""
    s = s.strip()
    if s.startswith("-"):
        return s[1:]
    if s.startswith("+"):
        return "-" + s[1:]
    return "-" + s


def _data_rows(path):
    with open(path, "r", encoding="utf-8") as f:
        for line in f:
            st = line.strip()
            if st and not st.startswith("#"):
                yield st.split()


def prep_phone(data, work, dn):
    """phone/DN gyroscope.txt + accelerometer.txt -> EuRoC IMU CSV; poses.txt -> TUM T_world_cam."""
    out = os.path.join(work, "phone_" + dn)
    imu = os.path.join(out, "imu0.csv")
    traj = os.path.join(out, "poses_T_world_cam.tum")
    if os.path.exists(imu) and os.path.exists(traj):
        return imu, traj
    os.makedirs(out, exist_ok=True)
    src = os.path.join(data, "phone", dn)
    gyro = list(_data_rows(os.path.join(src, "gyroscope.txt")))
    acc = list(_data_rows(os.path.join(src, "accelerometer.txt")))
    if len(gyro) != len(acc):
        raise RuntimeError("phone %s: %d gyro rows vs %d accel rows" % (dn, len(gyro), len(acc)))
    lines = ["#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
             "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]"]
    for k, (g, a) in enumerate(zip(gyro, acc)):
        if len(g) != 4 or len(a) != 4 or int(g[0]) != int(a[0]):
            raise RuntimeError("phone %s: row %d: gyro/accel stamps or field counts differ" % (dn, k + 1))
        lines.append(",".join([str(int(g[0]))] + g[1:] + a[1:]))
    _atomic_write(imu, "\n".join(lines) + "\n")
    # poses: t[ns] x y z qw qx qy qz with q = R_cam_world, xyz = camera centre in world.
    # TUM T_world_cam: q_world_cam = conj(q) -> (qx, qy, qz, qw) = (-qx, -qy, -qz, qw).
    lines = ["# t[s] tx ty tz qx qy qz qw  (T_world_cam; from phone/%s/poses.txt: q conjugated, "
             "centre as given)" % dn]
    for k, p in enumerate(_data_rows(os.path.join(src, "poses.txt"))):
        if len(p) != 8:
            raise RuntimeError("phone %s: poses.txt row %d has %d fields" % (dn, k + 1, len(p)))
        t, x, y, z, qw, qx, qy, qz = p
        lines.append(" ".join([_ns_to_s(t), x, y, z, _neg(qx), _neg(qy), _neg(qz), qw]))
    _atomic_write(traj, "\n".join(lines) + "\n")
    return imu, traj


def read_phone_scale(data, dn):
    rows = list(_data_rows(os.path.join(data, "phone", dn, "groundtruth.txt")))
    return float(rows[0][0])


def prep_keyframes(data, work, seed, prob=0.2):
    """MH_01 cam0_vio_stereo.tum with each pose kept with probability `prob` (random.Random(seed))."""
    out = os.path.join(work, "mh01_keyframes_s%d.tum" % seed)
    if os.path.exists(out):
        return out
    os.makedirs(work, exist_ok=True)
    rng = random.Random(seed)
    kept = []
    with open(os.path.join(data, "euroc", "MH_01_easy", "cam0_vio_stereo.tum"), "r", encoding="utf-8") as f:
        for line in f:
            st = line.strip()
            if not st:
                continue
            if st.startswith("#"):
                kept.append(st)
                continue
            if rng.random() < prob:
                kept.append(st)
    _atomic_write(out, "\n".join(kept) + "\n")
    return out


def _set_key(text, section, key, value):
    """Replaces `key:` (top level when section is None, else two-space indented under `section:`)
    in a YAML text, keeping any trailing comment. Raises when the key is not found."""
    lines = text.split("\n")
    in_sec = section is None
    for i, line in enumerate(lines):
        if section is not None:
            if re.match(r"^%s:\s*(#.*)?$" % re.escape(section), line):
                in_sec = True
                continue
            if in_sec and line and not line[0].isspace() and not line.startswith("#"):
                break
        if not in_sec:
            continue
        indent = "" if section is None else "  "
        m = re.match(r"^(%s%s:\s*)([^#]*?)(\s*#.*)?$" % (indent, re.escape(key)), line)
        if m:
            lines[i] = m.group(1) + value + (m.group(3) or "")
            return "\n".join(lines)
    raise KeyError("%s.%s not found in sim config" % (section, key))


SIM_VARIANTS = {
    # name: list of (section, key, value)
    "glitch25": [(None, "duration_s", "60"), ("camera", "rate_hz", "30"),
                 ("camera", "rotation_noise_deg", "0.1"),
                 ("camera", "outlier_fraction", repr(25 / 1800)),
                 ("camera", "outlier_rotation_deg", "10"), ("camera", "outlier_position_m", "0.3"),
                 ("camera", "time_offset_s", "0.020")],
    "glitch50": [(None, "duration_s", "60"), ("camera", "rate_hz", "30"),
                 ("camera", "rotation_noise_deg", "0.1"),
                 ("camera", "outlier_fraction", repr(50 / 1800)),
                 ("camera", "outlier_rotation_deg", "10"), ("camera", "outlier_position_m", "0.3"),
                 ("camera", "time_offset_s", "0.020")],
    "fast_poses": [("imu", "rate_hz", "100"), ("camera", "rate_hz", "300"),
                   ("camera", "rotation_noise_deg", "0.02"), ("camera", "position_noise_m", "0.0005"),
                   ("camera", "time_offset_s", "0.010")],
    "mocap120": [("camera", "rate_hz", "120"), ("camera", "rotation_noise_deg", "0.05"),
                 ("camera", "position_noise_m", "0.0005")],
    "sfm30_free": [("camera", "rate_hz", "30"), ("camera", "rotation_noise_deg", "0.2"),
                   ("camera", "position_noise_m", "0.005"), ("trajectory_world", "scale", "0.03")],
}
SIM_VARIANTS["glitch_drop1s"] = SIM_VARIANTS["glitch25"]


def prep_sim(camimu, work, name):
    """Writes WORK/sim_<name>.yaml from configs/sim_full.yaml and simulates into WORK/sim_<name>/."""
    os.makedirs(work, exist_ok=True)
    cfg = os.path.join(work, "sim_%s.yaml" % name)
    d = os.path.join(work, "sim_%s" % name)
    files = [os.path.join(d, f) for f in ("imu.csv", "trajectory.tum", "calibrate.yaml", "truth.yaml")]
    if name == "glitch_drop1s":
        files.append(os.path.join(d, "trajectory_orig.tum"))
    if all(os.path.exists(f) for f in files):
        return d
    with open(os.path.join(REPO, "configs", "sim_full.yaml"), "r", encoding="utf-8") as f:
        text = f.read()
    for sec, key, val in SIM_VARIANTS[name]:
        text = _set_key(text, sec, key, val)
    text = "# written by tools/any_rig/cases.py from configs/sim_full.yaml (variant %s)\n" % name + text
    _atomic_write(cfg, text)
    if not (os.path.exists(files[0]) and os.path.exists(files[1]) and os.path.exists(files[3])):
        if os.path.isdir(d):
            shutil.rmtree(d)
        p = subprocess.run([camimu, "simulate", "--config", cfg, "--output-dir", d],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        if p.returncode != 0:
            raise RuntimeError("simulate %s failed (exit %d): %s" % (name, p.returncode, p.stderr.strip()[:300]))
    if name == "glitch_drop1s":
        orig = os.path.join(d, "trajectory_orig.tum")
        traj = os.path.join(d, "trajectory.tum")
        if not os.path.exists(orig):
            shutil.copyfile(traj, orig)
        out, t0, dropped = [], None, 0
        with open(orig, "r", encoding="utf-8") as f:
            for line in f:
                st = line.strip()
                if st and not st.startswith("#"):
                    sec_s, _, frac = st.split()[0].partition(".")
                    ns = int(sec_s) * 1000000000 + int((frac + "000000000")[:9])  # exact, 9 decimals
                    if t0 is None:
                        t0 = ns
                    if 30000000000 <= ns - t0 < 31000000000:
                        dropped += 1
                        continue
                out.append(line.rstrip("\n"))
        if dropped == 0:
            raise RuntimeError("glitch_drop1s: no pose in [30 s, 31 s)")
        _atomic_write(traj, "\n".join(out) + "\n")
    return d


# ----------------------------------------------------------------------------- cases

def truth(R, p, dt, scale=None, approx=""):
    return {"R": R, "p": p, "dt": dt, "scale": scale, "approx": approx}


def build_cases(data, work):
    """Each case: name, kind ('direct' or 'sim'), prep() -> dict(args, truth, note)."""
    cases = []
    with open(os.path.join(data, "cases.json"), "r", encoding="utf-8") as f:
        cj = {c["name"]: c for c in json.load(f)}

    def cj_truth(name):
        T = cj[name]["T_imu_cam"]
        return truth([row[:3] for row in T[:3]], [T[0][3], T[1][3], T[2][3]], cj[name].get("time_offset_s"))

    def direct(name, imu, traj, fmt, extra, tr, note=""):
        def prep():
            return {"args": ["--imu", imu, "--trajectory", traj, "--trajectory-format", fmt] + extra,
                    "truth": tr, "note": note}
        cases.append((name, prep))

    D = data
    # 1 + 2: TUM-VI
    for room in ("room1", "room2"):
        imu = os.path.join(D, "tumvi", room, "imu0.csv")
        gt = os.path.join(D, "tumvi", room, "gt_imu.csv")
        n = "tumvi_%s_imu_gt" % room
        direct(n, imu, gt, "euroc-csv", [], cj_truth(n))
        direct(n + "_rot", imu, gt, "euroc-csv", ["--estimate", "rotation-only"], cj_truth(n))
    for room in ("room1", "room2"):
        n = "tumvi_%s_cam0" % room
        direct(n, os.path.join(D, "tumvi", room, "imu0.csv"), os.path.join(D, "tumvi", room, "cam0_gt.tum"),
               "tum", [], cj_truth(n))

    # 3: phone
    approx_dt = {"D1": 0.063, "D5": 0.0295}
    for dn in ("D1", "D5"):
        for mode in ("rot", "free"):
            name = "phone_%s_%s" % (dn, mode)

            def prep(dn=dn, mode=mode):
                imu, traj = prep_phone(D, work, dn)
                sc = read_phone_scale(D, dn)
                extra = ["--estimate", "rotation-only"] if mode == "rot" else ["--scale", "free"]
                return {"args": ["--imu", imu, "--trajectory", traj, "--trajectory-format", "tum"] + extra,
                        "truth": truth(PHONE_R_APPROX, None, approx_dt[dn], sc if mode == "free" else None,
                                       approx="R,dt"),
                        "note": ""}
            cases.append((name, prep))

    # 4 + 5: V2_01
    v2 = os.path.join(D, "euroc", "V2_01_easy")
    direct("V2_01_vislam_rp", os.path.join(v2, "imu0.csv"), os.path.join(v2, "rpg", "laptop_vislam_rp_V2_01.txt"),
           "tum", [], truth(I3, [0.0, 0.0, 0.0], -0.050, approx="R,p"))
    direct("V2_01_vio_stereo", os.path.join(v2, "imu0.csv"), os.path.join(v2, "rpg", "laptop_vio_stereo_V2_01.txt"),
           "tum", [], truth(I3, [0.0, 0.0, 0.0], None, approx="R,p"))
    direct("V2_01_gt_cam0", os.path.join(v2, "imu0.csv"), os.path.join(v2, "V201_GT_cam0.txt"),
           "orbslam3-euroc-gt", [], cj_truth("V2_01_gt_cam0"))

    # 6: EuRoC README rows
    euroc_truth = truth(EUROC_CAM0_R, EUROC_CAM0_P, 0.0)
    for name, seq, f in (("mh01_cam0_gt", "MH_01_easy", "cam0_groundtruth.tum"),
                         ("mh01_cam0_vio_stereo", "MH_01_easy", "cam0_vio_stereo.tum"),
                         ("v101_cam0_vio_openvins", "V1_01_easy", "cam0_vio_openvins.tum"),
                         ("v102_cam0_vio_evo", "V1_02_medium", "cam0_vio_evo.tum")):
        direct(name, os.path.join(D, "euroc", seq, "mav0", "imu0", "data.csv"), os.path.join(D, "euroc", seq, f),
               "tum", [], euroc_truth)

    # 7: keyframes
    for seed in (1, 2, 3):
        def prep(seed=seed):
            traj = prep_keyframes(D, work, seed)
            return {"args": ["--imu", os.path.join(D, "euroc", "MH_01_easy", "mav0", "imu0", "data.csv"),
                             "--trajectory", traj, "--trajectory-format", "tum"],
                    "truth": euroc_truth, "note": ""}
        cases.append(("mh01_keyframes_s%d" % seed, prep))

    # 8: simulations
    for sname in ("glitch25", "glitch50", "glitch_drop1s", "fast_poses", "mocap120", "sfm30_free"):
        def prep(sname=sname, camimu=None):
            d = prep_sim(camimu, work, sname)
            t = extract(load_yaml(os.path.join(d, "truth.yaml")))
            cfg = os.path.join(d, "calibrate.yaml")
            extra, note = [], ""
            if sname == "sfm30_free":
                with open(cfg, "r", encoding="utf-8") as f:
                    said_free = re.search(r"^scale:\s*free\b", f.read(), re.M) is not None
                extra = ["--scale", "free"]
                note = "calibrate.yaml says scale: free" if said_free else "calibrate.yaml does NOT say scale: free"
            return {"args": ["--config", cfg] + extra,
                    "truth": truth(t["R"], t["p"], t["dt"], t["scale"] if sname == "sfm30_free" else None),
                    "note": note, "needs_camimu": True}
        prep.needs_camimu = True
        cases.append(("sim_" + sname, prep))
    return cases


# ----------------------------------------------------------------------------- running

def run_case(name, prep, camimu, work, timeout_s):
    row = {"name": name, "rc": None, "res": None, "wall": None, "msgs": [], "truth": None, "note": ""}
    try:
        spec = prep(camimu=camimu) if getattr(prep, "needs_camimu", False) else prep()
    except Exception as e:  # preparation failure: report, do not abort
        row["rc"] = "prep"
        row["msgs"].append("prepare failed: %s" % str(e)[:200])
        return row
    row["truth"], row["note"] = spec["truth"], spec.get("note", "")
    out = os.path.join(work, "out", name)
    if os.path.isdir(out):
        shutil.rmtree(out)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    cmd = [camimu, "calibrate"] + spec["args"] + ["--output-dir", out]
    row["cmd"] = cmd
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                           timeout=timeout_s)
        rc, so, se = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:
        rc = "T"
        so = e.stdout if isinstance(e.stdout, str) else (e.stdout or b"").decode("utf-8", "replace")
        se = e.stderr if isinstance(e.stderr, str) else (e.stderr or b"").decode("utf-8", "replace")
    except OSError as e:
        rc, so, se = "exec", "", "error: cannot run %s: %s" % (camimu, e)
    row["wall"] = time.monotonic() - t0
    row["rc"] = rc
    with open(os.path.join(work, "out", name + ".stdout"), "w", encoding="utf-8") as f:
        f.write(so or "")
    with open(os.path.join(work, "out", name + ".stderr"), "w", encoding="utf-8") as f:
        f.write(se or "")
    for line in (se or "").splitlines():
        if re.search(r"warning|error", line, re.I):
            row["msgs"].append(line.strip()[:200])
    yml = os.path.join(out, "calibration.yaml")
    res = None
    if os.path.exists(yml):
        try:
            res = extract(load_yaml(yml))
        except Exception as e:
            row["msgs"].append("calibration.yaml unreadable: %s" % str(e)[:150])
    if res is None:
        res = parse_stdout(so or "")
    row["res"] = res
    return row


def metrics(row):
    r, t = row["res"], row["truth"]
    m = {}
    if not r or not t:
        return m
    if r.get("R") and t.get("R"):
        m["rot"] = rot_angle_deg(t["R"], r["R"])
    if r.get("sig_rot_deg"):
        m["rsig"] = norm(r["sig_rot_deg"])
        if "rot" in m and m["rsig"] > 0:
            m["r/s"] = m["rot"] / m["rsig"]
    if r.get("dt") is not None:
        m["dt"] = 1e3 * r["dt"]
        if t.get("dt") is not None:
            m["dterr"] = 1e3 * (r["dt"] - t["dt"])
    if r.get("sig_dt_s") is not None:
        m["dtsig"] = 1e3 * r["sig_dt_s"]
        if "dterr" in m and m["dtsig"] > 0:
            m["d/s"] = abs(m["dterr"]) / m["dtsig"]
    if r.get("p") is not None and t.get("p") is not None:
        e = [r["p"][i] - t["p"][i] for i in range(3)]
        m["perr"] = 1e3 * norm(e)
        if r.get("sig_p_m") and all(s > 0 for s in r["sig_p_m"]):
            m["p/s"] = max(abs(e[i]) / r["sig_p_m"][i] for i in range(3))
    if r.get("sig_p_m") and r.get("p") is not None:
        m["psig"] = 1e3 * norm(r["sig_p_m"])
    if t.get("scale") and r.get("scale") is not None:
        m["scerr"] = 100.0 * (r["scale"] - t["scale"]) / t["scale"]
        if r.get("sig_scale") is not None:
            m["scsig"] = 100.0 * r["sig_scale"] / t["scale"]
            if m["scsig"] > 0:
                m["sc/s"] = abs(m["scerr"]) / m["scsig"]
    return m


COLS = [("name", 24, None), ("rc", 4, None), ("status", 10, None), ("wall", 6, "%.1f"),
        ("rot", 7, "%.3f"), ("rsig", 7, "%.3f"), ("r/s", 6, "%.2f"),
        ("dt", 8, "%.2f"), ("dterr", 7, "%.2f"), ("dtsig", 6, "%.2f"), ("d/s", 6, "%.2f"),
        ("perr", 7, "%.2f"), ("psig", 7, "%.2f"), ("p/s", 6, "%.2f"),
        ("scerr", 7, "%.2f"), ("scsig", 6, "%.2f"), ("sc/s", 6, "%.2f"), ("src", 3, None)]


def fmt_row(row):
    m = metrics(row)
    res = row["res"] or {}
    vals = {"name": row["name"], "rc": str(row["rc"]), "status": str(res.get("status") or "-"),
            "wall": row["wall"], "src": res.get("src", "-")}
    vals.update(m)
    cells = []
    for key, w, f in COLS:
        v = vals.get(key)
        if v is None:
            s = "-"
        elif f is not None:
            s = f % v
        else:
            s = str(v)
        cells.append(s.ljust(w) if key in ("name", "status", "src") else s.rjust(w))
    return " ".join(cells)


def header():
    return " ".join(k.ljust(w) if k in ("name", "status", "src") else k.rjust(w) for k, w, _ in COLS)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", default=None, help="run only cases whose name contains this substring")
    ap.add_argument("--camimu", default=DEFAULT_CAMIMU, help="camimu binary (default build/app/camimu)")
    ap.add_argument("--jobs", type=int, default=1, help="parallel calibrate runs (default 1)")
    ap.add_argument("--data", default=DEFAULT_DATA)
    ap.add_argument("--work", default=DEFAULT_WORK)
    ap.add_argument("--timeout", type=float, default=900.0, help="seconds per calibrate run")
    ap.add_argument("--list", action="store_true", help="list case names and exit")
    a = ap.parse_args(argv)
    camimu = os.path.abspath(a.camimu)
    cases = build_cases(a.data, a.work)
    if a.only:
        cases = [c for c in cases if a.only in c[0]]
    if a.list:
        for n, _ in cases:
            print(n)
        return 0
    os.makedirs(a.work, exist_ok=True)
    print("camimu: %s  yaml parser: %s  cases: %d" % (camimu, "PyYAML" if _yaml else "builtin", len(cases)))
    print(header())
    sys.stdout.flush()
    rows = []

    def emit(row):
        print(fmt_row(row))
        t = row.get("truth") or {}
        if t.get("approx"):
            print("    truth approximate in: %s" % t["approx"])
        if row.get("note"):
            print("    note: %s" % row["note"])
        for msg in row["msgs"]:
            print("    stderr: %s" % msg)
        sys.stdout.flush()

    if a.jobs <= 1:
        for n, prep in cases:
            row = run_case(n, prep, camimu, a.work, a.timeout)
            rows.append(row)
            emit(row)
    else:
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
            futs = [ex.submit(run_case, n, prep, camimu, a.work, a.timeout) for n, prep in cases]
            for f in futs:  # print in case order
                row = f.result()
                rows.append(row)
                emit(row)
    try:
        with open(os.path.join(a.work, "results.json"), "w", encoding="utf-8") as f:
            json.dump([{"name": r["name"], "rc": r["rc"], "wall_s": r["wall"], "result": r["res"],
                        "truth": r["truth"], "metrics": metrics(r), "messages": r["msgs"],
                        "cmd": r.get("cmd")} for r in rows], f, indent=1)
    except Exception as e:
        print("could not write results.json: %s" % e)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        sys.exit(130)
