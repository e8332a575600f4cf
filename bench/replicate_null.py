#!/usr/bin/env python3
"""How often two sets of replicates differ by more than 2 se when nothing but the seeds differs.

The porosity/Poisson study compares two schemes cell by cell in combined standard errors,
z = (mean_a - mean_b) / sqrt(se_a^2 + se_b^2). With few members the se is itself uncertain, so
|z| > 2 happens by chance more often than 5%. This prints:

  1. scheme A against scheme B per cell and measure, on the seeds both have (up to --members);
  2. the null measured: each scheme against itself, seeds [0, n) against [n, 2n), in every
     cell that has 2n members;
  3. the null computed: the share of |z| > 2 for two n-member samples of one normal
     distribution (Monte Carlo), and the chance that all of M comparisons stay within 2 se.

Usage (docs/validation.md, "Porosity and Poisson ratio"):
  /usr/bin/python3 bench/replicate_null.py --a 'GLOBAL/points/*' 'EXTRA/*_global' \
      --b 'INDIV/points/*' 'EXTRA/*_individual' --members 3
Each directory holds a result.json (its scene inside: target.porosity, target.poisson,
resolution.seed).
"""
import argparse
import glob
import json
import math
import random
import statistics

MEASURES = [("R_rim", "rim_radius_m"), ("d_c", "depth_m"), ("R_app", "apparent_radius_m")]


def load(patterns):
    """{(porosity, poisson): {seed: {measure: value in cm}}}"""
    cells = {}
    for pattern in patterns:
        for d in sorted(glob.glob(pattern)):
            try:
                r = json.load(open(d + "/result.json"))
            except (OSError, ValueError):
                continue
            s = r["scene"]
            cell = (s["target"]["porosity"], s["target"]["poisson"])
            seed = s.get("resolution", {}).get("seed", 0)
            cells.setdefault(cell, {})[seed] = {m: 100.0 * r["crater"][k] for m, k in MEASURES}
    return cells


def z(a, b):
    se = math.sqrt(statistics.variance(a) / len(a) + statistics.variance(b) / len(b))
    return (statistics.mean(a) - statistics.mean(b)) / se if se > 0 else 0.0


def compare(label, cells_a, cells_b, seeds_a, seeds_b):
    out = []
    for cell in sorted(set(cells_a) & set(cells_b)):
        A, B = cells_a[cell], cells_b[cell]
        if not all(k in A for k in seeds_a) or not all(k in B for k in seeds_b):
            continue
        zs = [z([A[k][m] for k in seeds_a], [B[k][m] for k in seeds_b]) for m, _ in MEASURES]
        out += zs
        print(f"{label:28s} porosity {cell[0]:.2f} Poisson {cell[1]:.3f}  " +
              "  ".join(f"{m} {v:+.2f}" for (m, _), v in zip(MEASURES, zs)))
    return out


def summary(label, zs):
    if zs:
        print(f"{label}: {sum(abs(v) > 2 for v in zs)} of {len(zs)} beyond 2 se")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--a", nargs="+", required=True, help="scheme A's result directories (globs)")
    ap.add_argument("--b", nargs="+", required=True, help="scheme B's result directories (globs)")
    ap.add_argument("--members", type=int, default=3, help="members per side")
    ap.add_argument("--trials", type=int, default=200000, help="Monte Carlo trials")
    args = ap.parse_args()
    n = args.members
    A, B = load(args.a), load(args.b)
    first, second = list(range(n)), list(range(n, 2 * n))
    summary("A against B", compare("A against B", A, B, first, first))
    null = compare("A against A (other seeds)", A, A, first, second)
    null += compare("B against B (other seeds)", B, B, first, second)
    summary("the same scheme, other seeds", null)
    rng = random.Random(1)
    beyond = sum(abs(z([rng.gauss(0, 1) for _ in range(n)], [rng.gauss(0, 1) for _ in range(n)])) > 2
                 for _ in range(args.trials))
    p = beyond / args.trials
    m = 3 * len(set(A) & set(B))
    print(f"computed, {n} members a side: P(|z| > 2) = {p:.3f}; of {m} comparisons "
          f"{m * p:.1f} expected beyond, all within with probability {(1 - p) ** m:.2f} (independent)")


if __name__ == "__main__":
    main()
