#!/usr/bin/env python3
"""Compare two runs of tools/any_rig/cases.py field by field: status, and each estimate's change
in units of its (base) sigma. Usage: compare.py BASE/results.json NEW/results.json [--max-sigma 0.1]
Prints one row per case and exits 1 when a status changed or an estimate moved by more than
--max-sigma of its sigma (issue 30's bar: 0.1)."""
import argparse, json, math, sys


def rot_angle_deg(Ra, Rb):
    # |Ra - Rb|_F = 2 sqrt(2) sin(angle / 2): well conditioned near 0, unlike acos of the trace.
    f = math.sqrt(sum((Ra[i][k] - Rb[i][k]) ** 2 for i in range(3) for k in range(3)))
    return math.degrees(2 * math.asin(min(1.0, f / (2 * math.sqrt(2)))))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("base")
    ap.add_argument("new")
    ap.add_argument("--max-sigma", type=float, default=0.1)
    a = ap.parse_args()
    base = {c["name"]: c for c in json.load(open(a.base))}
    new = {c["name"]: c for c in json.load(open(a.new))}
    bad = False
    print(f"{'case':28s} {'status':22s} {'R/sig':>7s} {'dt/sig':>7s} {'p/sig':>7s} {'sc/sig':>7s} {'sig ratio':>9s}")
    for name, b in base.items():
        n = new.get(name)
        if n is None:
            print(f"{name:28s} missing in new"); bad = True; continue
        rb, rn = b.get("result") or {}, n.get("result") or {}
        st = f"{rb.get('status')}->{rn.get('status')}" if rb.get("status") != rn.get("status") else str(rb.get("status"))
        bad |= rb.get("status") != rn.get("status")
        cols, ratios = [], []
        def sig_move(x, y, s):
            if x is None or y is None or not s:
                return None
            return abs(x - y) / s
        if rb.get("R") and rn.get("R") and rb.get("sig_rot_deg"):
            s = min(rb["sig_rot_deg"]); cols.append(rot_angle_deg(rb["R"], rn["R"]) / s if s else None)
        else:
            cols.append(None)
        cols.append(sig_move(rb.get("dt"), rn.get("dt"), rb.get("sig_dt_s")))
        if rb.get("p") and rn.get("p") and rb.get("sig_p_m"):
            cols.append(max(abs(rb["p"][k] - rn["p"][k]) / rb["sig_p_m"][k] for k in range(3) if rb["sig_p_m"][k]))
        else:
            cols.append(None)
        cols.append(sig_move(rb.get("scale"), rn.get("scale"), rb.get("sig_scale")))
        for key in ("sig_rot_deg", "sig_p_m"):
            if rb.get(key) and rn.get(key):
                ratios += [rn[key][k] / rb[key][k] for k in range(3) if rb[key][k]]
        for key in ("sig_dt_s", "sig_scale"):
            if rb.get(key) and rn.get(key):
                ratios.append(rn[key] / rb[key])
        bad |= any(c is not None and c > a.max_sigma for c in cols)
        fmt = lambda c: f"{c:7.4f}" if c is not None else f"{'-':>7s}"
        rr = f"{min(ratios):.3f}-{max(ratios):.3f}" if ratios else "-"
        print(f"{name:28s} {st:22s} " + " ".join(fmt(c) for c in cols) + f" {rr:>9s}")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
