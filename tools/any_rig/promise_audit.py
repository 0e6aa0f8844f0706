#!/usr/bin/env python3
"""Promise audit: a `status: ok` must never be wrong. Simulates N phone-like recordings with
random conditions (clock bases seconds apart, accelerometers reading 2-5 % low, free scale,
correlated SfM position noise, weak motion, clock drift), calibrates each with default options,
and counts every `ok` whose estimate is further than --bound sigmas from the truth.

Usage:
  python3 tools/any_rig/promise_audit.py [--camimu build/app/camimu] [-n 40] [--seed 1] [--jobs 2] [--metric] [--hard] [--gyro] [--glitches]

Prints one row per recording (the columns of tools/any_rig/cases.py) and a last line
`audit: N ok, M refused (exit 3/4), K wrong ok`, then how many misses beyond the bound chance
alone would give if every sigma were right and Gaussian (see `chance_misses`); exits 1 when K > 0.
`--sum OUTPUT...` totals the printed outputs of several runs (seeds, mixes) the same way.
Pure Python 3 (cases.py's helpers). Deterministic for a given --seed.
"""

import argparse
import concurrent.futures
import math
import os
import random
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases  # noqa: E402  (same folder)

EUROC_T = ("[[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975], "
           "[0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768], "
           "[-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949], [0, 0, 0, 1]]")
# configs/sim_full.yaml's motion, its amplitudes multiplied by `gain` below.
ROT_TERMS = [([0.6, 0, 0], 0.282842712, 0.3), ([0, 0.5, 0], 0.346410162, 1.1), ([0, 0, 0.9], 0.447213595, 2.0),
             ([0.25, 0, 0], 0.663324958, 0.7), ([0, 0.25, 0], 0.721110255, 1.9), ([0, 0, 0.3], 0.529150262, 0.4)]
POS_TERMS = [([0.8, 0, 0], 0.173205081, 0.0), ([0, 0.6, 0], 0.223606798, 1.3), ([0, 0, 0.3], 0.264575131, 2.1)]


def phone_config(k, rng, metric, hard, gyro, glitches):
    """A random phone-like simulation config (text) and a short description."""
    gain = rng.uniform(0.1, 0.4) if hard else rng.uniform(0.25, 1.0)  # against sim_full's motion
    a_low = [rng.uniform(0.95, 0.98)] * 3 if rng.random() < 0.5 else [rng.uniform(0.95, 0.98) for _ in range(3)]
    g_m = [rng.uniform(0.98, 1.02) for _ in range(3)] if hard or gyro else [1.0, 1.0, 1.0]
    scale = 10 ** rng.uniform(-1.5, 1.0)
    scale = 1.0 if metric else scale  # metric: calibrate.yaml says scale: fixed
    clock = rng.choice([0.0, rng.uniform(-5, 5)])
    drift = rng.choice([0.0, 0.0, rng.uniform(-60, 60)])
    corr = rng.choice([0.0, rng.uniform(0.1, 1.0)])
    c = {
        "duration_s": rng.choice([20, 30, 45, 60] if hard else [45, 60, 90, 120]),
        "imu_rate": rng.choice([100, 200, 400]),
        "cam_rate": rng.choice([10, 15, 30]),
        "dt": rng.uniform(-0.05, 0.05),
        "rot_noise": rng.uniform(0.05, 1.0 if hard else 0.4),
        "pos_noise": rng.uniform(0.001, 0.02 if hard else 0.01),
    }
    rot = "\n".join("    - {amplitude_rad: [%g, %g, %g], frequency_hz: %s, phase_rad: %s}"
                    % (gain * a[0], gain * a[1], gain * a[2], f, ph) for a, f, ph in ROT_TERMS)
    pos = "\n".join("    - {amplitude_m: [%g, %g, %g], frequency_hz: %s, phase_rad: %s}"
                    % (gain * a[0], gain * a[1], gain * a[2], f, ph) for a, f, ph in POS_TERMS)
    text = f"""# tools/any_rig/promise_audit.py recording {k}
preset: full
seed: {1000 + k}
duration_s: {c['duration_s']}
imu:
  rate_hz: {c['imu_rate']}
  gyro_noise_density_radps_sqrthz: {rng.uniform(1e-4, 5e-4):.6g}
  accel_noise_density_mps2_sqrthz: {rng.uniform(1e-3, 5e-3):.6g}
  gyro_bias_radps: [{rng.uniform(-0.01, 0.01):.6g}, {rng.uniform(-0.01, 0.01):.6g}, {rng.uniform(-0.01, 0.01):.6g}]
  accel_bias_mps2: [{rng.uniform(-0.1, 0.1):.6g}, {rng.uniform(-0.1, 0.1):.6g}, {rng.uniform(-0.1, 0.1):.6g}]
  accel_matrix: [{a_low[0]:.6g}, {a_low[1]:.6g}, {a_low[2]:.6g}]
  gyro_matrix: [{g_m[0]:.6g}, {g_m[1]:.6g}, {g_m[2]:.6g}]
camera:
  rate_hz: {c['cam_rate']}
  T_imu_cam: {EUROC_T}
  time_offset_s: {c['dt']:.6g}
  clock_offset_s: {clock:.6g}
  clock_drift_ppm: {drift:.6g}
  rotation_noise_deg: {c['rot_noise']:.6g}
  position_noise_m: {c['pos_noise']:.6g}
  position_noise_correlation_s: {corr:.6g}
  outlier_fraction: {0.015 if glitches else 0}
  outlier_rotation_deg: 5
  outlier_position_m: 0.2
  drop_fraction: {0.05 if glitches else 0}
trajectory_world:
  rotation_rad: [{rng.uniform(-3, 3):.6g}, {rng.uniform(-3, 3):.6g}, {rng.uniform(-3, 3):.6g}]
  p_traj_world_m: [{rng.uniform(-5, 5):.6g}, {rng.uniform(-5, 5):.6g}, 0]
  scale: {scale:.6g}
motion:
  rotation_terms:
{rot}
  position_terms:
{pos}
"""
    desc = "gain %.2f accel %.3f scale %.3g clock %+.2f s drift %+.0f ppm corr %.2f s %d/%d Hz %d s" % (
        gain, sum(a_low) / 3, scale, clock, drift, corr, c["imu_rate"], c["cam_rate"], c["duration_s"])
    return text, desc, drift != 0.0


def run_one(k, text, desc, drift, camimu, work, bound):
    d = os.path.join(work, "rec%03d" % k)
    if os.path.isdir(d):
        shutil.rmtree(d)
    os.makedirs(d)
    cfg = os.path.join(work, "rec%03d.yaml" % k)
    with open(cfg, "w", encoding="utf-8") as f:
        f.write(text)
    p = subprocess.run([camimu, "simulate", "--config", cfg, "--output-dir", d], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, universal_newlines=True)
    if p.returncode != 0:
        return {"name": "rec%03d" % k, "rc": "sim", "res": None, "wall": 0.0, "msgs": [p.stderr[:200]],
                "truth": None, "note": desc}, []
    t = cases.extract(cases.load_yaml(os.path.join(d, "truth.yaml")))
    prep = lambda: {"args": ["--config", os.path.join(d, "calibrate.yaml")],  # noqa: E731
                    "truth": cases.truth(t["R"], t["p"], None if drift else t["dt"], t["scale"]), "note": desc}
    row = cases.run_case("rec%03d" % k, prep, camimu, work, 300)
    m = cases.metrics(row)
    wrong = [key for key in ("r/s", "d/s", "p/s", "sc/s")
             if row["rc"] == 0 and (row["res"] or {}).get("status") == "ok" and m.get(key, 0.0) > bound]
    return row, wrong


def chance_checks(m):
    """Gaussian tails an `ok` row is judged on: one each for the offset and the scale, three for the
    lever arm (its p/s is the largest of three axes) and one for the rotation. r/s divides the angle
    by the norm of the three sigmas, so its tail beyond a bound is at most one Gaussian tail's (all
    the error on one axis) and far less when the axes share it: the sum is an upper bound."""
    return sum({"r/s": 1, "d/s": 1, "p/s": 3, "sc/s": 1}[key] for key in ("r/s", "d/s", "p/s", "sc/s") if key in m)


def chance_misses(n_checks, bound, k):
    """Expected misses beyond `bound` over n_checks Gaussian tails (two-sided), and the Poisson
    probability of k or more. Session 22: with right sigmas, 4-sigma misses come about once in
    3 000 `ok`s, so over thousands of recordings a count of 0 is not what honest sigmas give."""
    expected = n_checks * math.erfc(bound / math.sqrt(2.0))
    p_below = sum(math.exp(-expected) * expected ** i / math.factorial(i) for i in range(k))
    return expected, max(0.0, 1.0 - p_below)


def sum_outputs(paths, bound):
    """Totals of earlier runs' printed `audit:` and `chance:` lines (e.g. one file per seed)."""
    n_ok = n_refused = n_wrong = n_checks = n_rec = 0
    for path in paths:
        with open(path, encoding="utf-8") as f:
            text = f.read()
        a = re.search(r"^audit: (\d+) ok, (\d+) refused .*?, (\d+) wrong ok .*?, (\d+) recordings$", text, re.M)
        c = re.search(r"^chance: .* over (\d+) checks", text, re.M)
        if not a or not c:
            print("%s: no audit and chance lines (an unfinished run, or one before the chance line)" % path)
            return 2
        n_ok, n_refused, n_wrong, n_rec = (x + int(y) for x, y in zip((n_ok, n_refused, n_wrong, n_rec), a.groups()))
        n_checks += int(c.group(1))
    expected, p_tail = chance_misses(n_checks, bound, n_wrong)
    print("sum of %d runs: %d ok, %d refused, %d wrong ok, %d recordings; by chance at most %.3f expected over %d"
          " checks beyond %.1f sigma; P(>= %d) <= %.3f"
          % (len(paths), n_ok, n_refused, n_wrong, n_rec, expected, n_checks, bound, n_wrong, p_tail))
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--camimu", default=cases.DEFAULT_CAMIMU)
    ap.add_argument("--work", default="/tmp/promise_audit")
    ap.add_argument("-n", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--metric", action="store_true", help="metric trajectories (scale fixed) instead of free scale")
    ap.add_argument("--hard", action="store_true",
                    help="weaker motion (0.1-0.4), 20-60 s, noisier poses, gyro scale errors of up to 2 %%")
    ap.add_argument("--gyro", action="store_true", help="gyro scale errors of up to 2 %% per axis (implied by --hard)")
    ap.add_argument("--glitches", action="store_true", help="1.5 %% glitch poses (5 deg, 0.2 m) and 5 %% dropped frames")
    # 4 sigma: over ~4 checks on 40 recordings a correct sigma exceeds it by chance with
    # probability ~1 % (Gaussian two-sided 6.3e-5 per check).
    ap.add_argument("--bound", type=float, default=4.0)
    ap.add_argument("--sum", nargs="+", metavar="OUTPUT", help="only total the printed outputs of earlier runs")
    a = ap.parse_args()
    if a.sum:
        return sum_outputs(a.sum, a.bound)
    rng = random.Random(a.seed)
    specs = [(k,) + phone_config(k, rng, a.metric, a.hard, a.gyro, a.glitches) for k in range(a.n)]
    os.makedirs(a.work, exist_ok=True)
    print(cases.header() + "  conditions")
    n_ok = n_refused = n_wrong = n_checks = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        futs = [ex.submit(run_one, k, text, desc, drift, a.camimu, a.work, a.bound) for k, text, desc, drift in specs]
        for fut in futs:
            row, wrong = fut.result()
            status = (row["res"] or {}).get("status")
            n_ok += status == "ok"
            n_refused += row["rc"] in (3, 4)
            n_wrong += bool(wrong)
            if row["rc"] == 0 and status == "ok":
                n_checks += chance_checks(cases.metrics(row))
            print(cases.fmt_row(row) + "  " + row["note"] + ("  WRONG OK: " + ",".join(wrong) if wrong else ""),
                  flush=True)
    print("audit: %d ok, %d refused (exit 3/4), %d wrong ok (bound %.1f sigma), %d recordings"
          % (n_ok, n_refused, n_wrong, a.bound, a.n))
    expected, p_tail = chance_misses(n_checks, a.bound, n_wrong)
    print("chance: with right Gaussian sigmas, at most %.3f misses beyond %.1f sigma expected over %d checks"
          "; P(>= %d) <= %.3f" % (expected, a.bound, n_checks, n_wrong, p_tail))
    return 1 if n_wrong else 0


if __name__ == "__main__":
    sys.exit(main())
