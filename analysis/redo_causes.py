#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Issue 34: why error-controlled steps were redone, from a run's redo log.

The log is written when SHEARJAM_REDO_LOG=PATH is set (sim/RedoDiagnosis.hpp): one row per
accepted step and one per redone trial, with the place of the trial's largest error term ('x' a
position, 's' a sliding slip, 'r' a rolling slip, 'g' the rate), the pair named there with its gap
and contact flags at the step's start and end, and the step's onsets, releases and cone changes
anywhere. Prints the breakdown: causes, places, how often steps with and without a redo contain
an event anywhere, the named springs' state change and overlap, and how the error compares with
the widest stretch the named spring can hold (its cone, mu F_n / k_t), when the named contact
began, and how many redone trials an estimate with each stretch bounded by its cone's diameter
would have passed.

  /usr/bin/python3 analysis/redo_causes.py LOG.csv [--mu-s 1 --mu-r 0 --kt-ratio 0.5 --kr-ratio 0.5]
"""
import argparse
import collections

from shearjam_analysis.tables import read_rows


def quantiles(values, ps=(0.1, 0.25, 0.5, 0.75, 0.9)):
    v = sorted(values)
    return [v[int(p * (len(v) - 1))] for p in ps] if v else []


def spring_state(flags, rolling=False):
    f = int(flags)
    if not f & 1:
        return "apart"
    if rolling:
        return "capped" if f & 4 else "held"
    return "slide" if f & 2 else "stick"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("log")
    ap.add_argument("--mu-s", type=float, default=1.0, help="physics.mu_s")
    ap.add_argument("--mu-r", type=float, default=0.0, help="physics.mu_r")
    ap.add_argument("--kt-ratio", type=float, default=0.5, help="physics.kt_ratio")
    ap.add_argument("--kr-ratio", type=float, default=0.5, help="physics.kr_ratio")
    a = ap.parse_args()
    rows = read_rows(a.log)
    acc = [r for r in rows if r["accepted"] == "1"]
    rej = [r for r in rows if r["accepted"] == "0"]
    n = len(rej)
    print(f"accepted {len(acc)}, redone {n} ({n / max(1, n + len(acc)):.1%} of attempts)")
    for name, c in collections.Counter(r["cause"] for r in rej).most_common():
        print(f"  cause {name}: {c} ({c / n:.1%})")
    for name, c in collections.Counter(r["where"] for r in rej).most_common():
        print(f"  largest term at '{name}': {c}")
    for label, rs in (("accepted", acc), ("redone", rej)):
        share = lambda key: sum(1 for r in rs if int(r[key]) > 0) / max(1, len(rs))
        mean = lambda key: sum(int(r[key]) for r in rs) / max(1, len(rs))
        print(f"  {label} steps with an onset anywhere {share('onsets'):.0%} (mean "
              f"{mean('onsets'):.2f}), a release {share('releases'):.0%}, a cone change "
              f"{share('cones'):.0%} (mean {mean('cones'):.2f})")
    located = [r for r in rej if r["where"] in "sr" and r["where"] != ""]
    for where in "sr":
        rs = [r for r in located if r["where"] == where]
        if not rs:
            continue
        roll = where == "r"
        changes = collections.Counter(
            (spring_state(r["flags0"], roll), spring_state(r["flags1"], roll)) for r in rs)
        print(f"  '{where}' redos, the named spring start -> end: " +
              ", ".join(f"{s0}->{s1} {c}" for (s0, s1), c in changes.most_common()))
        d0 = [-float(r["h0"]) for r in rs]
        d1 = [-float(r["h1"]) for r in rs]
        print("    overlap at start (10/25/50/75/90%): " +
              " ".join(f"{v:.2e}" for v in quantiles(d0)))
        print("    overlap at end:                     " +
              " ".join(f"{v:.2e}" for v in quantiles(d1)))
        # The cone holds |xi| <= mu_s F_n / k_t = mu_s delta / kt_ratio (|psi|: mu_r, k_r).
        mu, ratio = (a.mu_r, a.kr_ratio) if roll else (a.mu_s, a.kt_ratio)
        cone = lambda r: mu * max(-float(r["h0"]), -float(r["h1"])) / ratio
        over = sum(1 for r in rs if cone(r) < float(r["error"]))
        under_tol = sum(1 for r in rs if cone(r) < float(r["tol"]))
        print(f"    error wider than the spring's cone: {over} of {len(rs)}; cone narrower than "
              f"the tolerance: {under_tol}")
        if "contact_age" in rs[0]:
            ages = collections.Counter(int(r["contact_age"]) for r in rs)
            print("    the named contact began k accepted steps before (0: earlier): " +
                  ", ".join(f"k={k} {c}" for k, c in sorted(ages.items())))
    if rej and "cone_bounded" in rej[0]:
        held = [r for r in rej if r["cause"] != "unusable"]
        passing = sum(1 for r in held if float(r["cone_bounded"]) <= float(r["tol"]))
        print(f"  redos whose estimate, each stretch bounded by its cone's diameter, is within the "
              f"tolerance: {passing} of {len(held)} (the same trials; not a rerun)")
    print("  error/tol of the redone (10/25/50/75/90%): " +
          " ".join(f"{v:.2f}" for v in quantiles(float(r["error"]) / float(r["tol"])
                                                 for r in rej if r["cause"] != "unusable")))


if __name__ == "__main__":
    main()
