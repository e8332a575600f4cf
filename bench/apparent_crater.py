#!/usr/bin/env python3
"""The apparent crater (the cavity below the pre-impact level: its radius and volume) of every
run in a study's work folder, pooled by geometry: mean +- standard error.

The engine records it in result.json (crater.apparent_radius_m, crater.apparent_volume_m3, from
crater_profile.cpp). For runs made before it did, this recomputes it from their profile.csv the
same way (bins without a surface interpolated, the level crossing interpolated between bin
centres, 2 pi r dr (level - z) summed inside it); where result.json has it, the two are checked
against each other. Also the largest rise of the gravitational energy (energy.csv, x 4 for a 3d
quarter: the full target's), the work done lifting the ejecta and the rim.

With --profile, also the mean surface profile of each geometry: per radial bin, the mean over
the runs of the surface height above the pre-impact level (cm).

Usage: /usr/bin/python3 bench/apparent_crater.py studies/rz_vs_3d_ensemble/points [--profile]
"""
import csv, json, math, os, statistics, sys


def pre_impact_level(rows):
    """The pre-impact surface level of a profile: the mean of its bins' initial tops."""
    return statistics.mean(v for v in (float(x["z_initial_m"]) for x in rows) if not math.isnan(v))


def apparent(rows):
    r = [float(x["r_m"]) for x in rows]
    z = [float(x["z_surface_m"]) for x in rows]
    level = pre_impact_level(rows)
    n, bin_ = len(z), r[1] - r[0]
    fill = list(z)
    for b in range(n):
        if not math.isnan(fill[b]):
            continue
        lo, hi = b, b
        while lo > 0 and math.isnan(z[lo]):
            lo -= 1
        while hi + 1 < n and math.isnan(z[hi]):
            hi += 1
        l, u = not math.isnan(z[lo]), not math.isnan(z[hi])
        if l and u:
            fill[b] = z[lo] + (z[hi] - z[lo]) * (b - lo) / (hi - lo)
        elif l or u:
            fill[b] = z[lo] if l else z[hi]
    if math.isnan(fill[0]) or fill[0] >= level:
        return None
    vol = deepest = 0.0
    for b in range(n):
        if math.isnan(fill[b]):
            return None
        if fill[b] >= level:
            if deepest <= 0.25 * bin_:
                return None
            f = (level - fill[b - 1]) / (fill[b] - fill[b - 1])
            return r[b - 1] + f * (r[b] - r[b - 1]), vol
        vol += 2 * math.pi * r[b] * bin_ * (level - fill[b])
        deepest = max(deepest, level - fill[b])
    return None


def mean_se(v):
    m = statistics.mean(v)
    return m, (statistics.stdev(v) / math.sqrt(len(v)) if len(v) > 1 else float("nan"))


def main(points, profile=False):
    by = {}
    for d in sorted(os.listdir(points)):
        p = os.path.join(points, d)
        if not os.path.exists(os.path.join(p, "result.json")):
            continue
        res = json.load(open(os.path.join(p, "result.json")))
        scene = res["scene"]
        g = scene.get("geometry", "3d")
        if g == "3d" and scene.get("symmetry", {}).get("x") and scene.get("symmetry", {}).get("y"):
            g = "3d/4"
        rows = list(csv.DictReader(open(os.path.join(p, "profile.csv"))))
        a = apparent(rows)
        c = res["crater"]
        if "apparent_radius_m" in c and a is not None:
            assert abs(c["apparent_radius_m"] - a[0]) < 1e-9 and abs(c["apparent_volume_m3"] - a[1]) < 1e-12, d
        e = list(csv.DictReader(open(os.path.join(p, "energy.csv"))))
        f = 4.0 if g == "3d/4" else 1.0
        g0 = float(e[0]["gravitational_J"])
        lift = f * max(float(x["gravitational_J"]) - g0 for x in e)
        s = by.setdefault(g, {"R_rim": [], "R_app": [], "V_app": [], "lift": [], "rows": []})
        s["rows"].append(rows)
        if c["rim_found"]:
            s["R_rim"].append(100 * c["rim_radius_m"])
        if a is not None:
            s["R_app"].append(100 * a[0])
            s["V_app"].append(1e6 * a[1])
        s["lift"].append(1e3 * lift)
    print("| geometry | runs | R_rim (cm) | apparent radius (cm) | apparent volume (cm^3) | largest lift of the gravitational energy (mJ) |")
    print("|---|---|---|---|---|---|")
    for g, s in by.items():
        cells = ["%.3f +- %.3f" % mean_se(s[k]) if s[k] else "" for k in ("R_rim", "R_app")]
        cells += ["%.1f +- %.1f" % mean_se(s["V_app"]) if s["V_app"] else "", "%.2f +- %.2f" % mean_se(s["lift"])]
        print("| %s | %d | %s |" % (g, len(s["lift"]), " | ".join(cells)))
    if profile:
        print_mean_profiles(by)


def print_mean_profiles(by):
    """Mean height above the pre-impact level per radial bin (cm), one column per geometry."""
    names = list(by)
    n = min(len(rows) for s in by.values() for rows in s["rows"])
    r = [100 * float(x["r_m"]) for x in next(iter(by.values()))["rows"][0][:n]]
    mean = {}
    for g in names:
        runs = [(rows, pre_impact_level(rows)) for rows in by[g]["rows"]]
        cols = []
        for b in range(n):
            v = [float(rows[b]["z_surface_m"]) - level for rows, level in runs]
            v = [x for x in v if not math.isnan(x)]
            cols.append(100 * statistics.mean(v) if v else float("nan"))
        mean[g] = cols
    print()
    print("| r (cm) | " + " | ".join(names) + " |")
    print("|---" * (len(names) + 1) + "|")
    for b in range(n):
        print("| %.2f | " % r[b] + " | ".join("%.2f" % mean[g][b] for g in names) + " |")


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--profile"]
    main(args[0] if args else "studies/rz_vs_3d_ensemble/points", "--profile" in sys.argv[1:])
