#!/usr/bin/python3
"""Draw one figure of a craterlab study from the data `sweep plot` prepared from its database (JSON).

Usage: plot_study.py DATA.json OUT [png|svg] (default png). Only drawing happens here: the numbers (pi groups,
fits, sound speeds) come from the C++ analysis library through `sweep plot`, so that tables and
figures cannot disagree. Needs Debian's python3-matplotlib (/usr/bin/python3).
"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def values(v):
    """A series from the data file: JSON null (a NaN of the database) as NaN."""
    return [float("nan") if x is None else x for x in v]


def scaling(d, ax):
    for m in d["materials"]:
        ax.loglog(m["pi_2"], m["pi_R"], "o", label=f"{m['material']} (simulated)")
        if "fit" in m:
            lo, hi = min(m["pi_2"]), max(m["pi_2"])
            xs = [lo * (hi / lo) ** (k / 20) for k in range(21)]
            f = m["fit"]
            ax.loglog(xs, [10 ** f["log10_K"] * x ** f["a"] for x in xs], "-",
                      label=f"{m['material']} fit a = {f['a']:.3f} ± {f['se_a']:.3f}")
            a_exp = m.get("a_experiment")
            if a_exp is not None and not math.isnan(a_exp):
                # Experimental slope through the geometric mean of the simulated points.
                gx = math.exp(sum(math.log(x) for x in m["pi_2"]) / len(m["pi_2"]))
                gy = math.exp(sum(math.log(y) for y in m["pi_R"]) / len(m["pi_R"]))
                ax.loglog(xs, [gy * (x / gx) ** a_exp for x in xs], "--",
                          label=f"{m['material']} experiment a = {a_exp:.2f}")
    ax.set_xlabel(r"$\pi_2 = g r_p / v^2$")
    ax.set_ylabel(r"$\pi_R = R (\rho_t / m_p)^{1/3}$")
    ax.set_title("Crater pi-scaling (gravity regime)")


def attenuation(d, ax):
    for r in d["runs"]:
        ax.loglog(values(r["l_over_rp"]), values(r["P_over_P0"]), ".", ms=2, alpha=0.4, label=r["label"])
        if r.get("alpha") is not None:  # null when the shock never reached the container
            xs = [1, max(values(r["l_over_rp"]))]
            ax.loglog(xs, [10 ** r["B"] * x ** (-r["alpha"]) for x in xs], "-",
                      label=f"fit alpha = {r['alpha']:.2f}, B = {r['B']:.2f}")
    ax.set_xlabel(r"$l / r_p$")
    ax.set_ylabel(r"$P / P_0$, $P_0 = \rho_0 g r_p$")
    ax.set_title("Pressure when the shock reaches the container")


def peak_pressure(d, ax):
    for r in d["runs"]:
        if not r["curve"]:
            continue
        line, = ax.loglog([c[0] for c in r["curve"]], [c[1] for c in r["curve"]], "o", ms=3, label=r["label"])
        if "fit" in r:
            f = r["fit"]
            xs = f["range"]
            ax.loglog(xs, [10 ** f["B"] * x ** (-f["alpha"]) for x in xs], "-", color=line.get_color(),
                      label=f"fit alpha = {f['alpha']:.2f}")
    ax.set_xlabel(r"$l / r_p$ (start position)")
    ax.set_ylabel(r"peak $(P - P_{start}) / P_0$, $P_0 = \rho_0 g r_p$")
    ax.set_title("Peak-pressure envelope (most shocked particle per distance)")


def seismic(d, ax):
    # The raw peak (every step's acceleration) and, where recorded, the accelerometer's: the
    # same particles' velocity through a two-pole low-pass of the stated bandwidth.
    for r in d["runs"]:
        if not r["curve"]:
            continue
        q = [c[1] for c in r["curve"]]
        a = [c[2] for c in r["curve"]]
        line, = ax.loglog(q, a, "o-", ms=3, lw=0.8, label=r["label"] + " (raw)")
        if "fit" in r:
            f = r["fit"]
            xs = [1.0, max(q)]
            ax.loglog(xs, [f["coefficient"] * x ** f["exponent"] for x in xs], "--", color=line.get_color(),
                      label=f"raw fit exponent {f['exponent']:.2f}")
        filtered = [c[3] if len(c) > 3 else None for c in r["curve"]]
        if any(v is not None for v in filtered):
            ax.loglog(q, values(filtered), "s:", ms=2, color=line.get_color(),
                      label=f"{r['label']} ({r.get('bandwidth_hz', 0) / 1e3:.0f} kHz accelerometer)")
        if "filtered_fit" in r:
            f = r["filtered_fit"]
            xs = [1.0, max(q)]
            ax.loglog(xs, [f["coefficient"] * x ** f["exponent"] for x in xs], "-.", color=line.get_color(),
                      label=f"filtered fit exponent {f['exponent']:.2f}")
    ax.axhline(98.0, color="k", lw=0.5, ls=":")
    ax.annotate("10 g", (ax.get_xlim()[0], 98.0), fontsize=7)
    ax.set_xlabel(r"distance / $R_{rim}$")
    ax.set_ylabel(r"peak $|a_z|$ near 0.5 cm depth [m/s$^2$]")
    ax.set_title("Peak vertical acceleration")


def sound_speed(d, ax):
    for m in d["materials"]:
        ax.semilogx(m["P_pa"], m["vp"], "-", label=f"{m['material']} $V_p$")
        ax.semilogx(m["P_pa"], m["vs"], "--", label=f"{m['material']} $V_s$")
    ax.set_xlabel("pressure [Pa]")
    ax.set_ylabel("wave speed [m/s]")
    ax.set_title("Granular (Walton) sound speeds, porosity 0.4, Poisson 0.25")


def profile(d, ax):
    for r in d["runs"]:
        # Height above the pre-impact surface (the start lattice's top sits h/2 below z = 0).
        dz = [100 * (z - z0) for z, z0 in zip(values(r["z_surface_m"]), values(r["z_initial_m"]))]
        line, = ax.plot([100 * x for x in r["r_m"]], dz, "-", label=r["label"])
        if r.get("R_rim_m", 0) > 0:
            ax.axvline(100 * r["R_rim_m"], color=line.get_color(), ls=":", lw=0.8)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("r [cm] (dotted: R_rim)")
    ax.set_ylabel("height above the pre-impact surface [cm]")
    ax.set_title("Crater profiles")


def tradeoff(d, ax):
    cols = d["columns"]
    wall = [float(r[cols.index("wall_s")]) for r in d["rows"]]
    err = [abs(float(r[cols.index("change_vs_reference_pct")] or 0)) for r in d["rows"]]
    labels = [r[0] for r in d["rows"]]
    ax.loglog(wall, [max(e, 1e-3) for e in err], "o-")
    for w, e, lab in zip(wall, err, labels):
        ax.annotate(f"{d['axis']} = {lab}", (w, max(e, 1e-3)), fontsize=7)
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel(r"|$R_{rim}$ change vs reference| [%]")
    ax.set_title("Speed-accuracy trade")


def ensemble(d, ax):
    # Each point's replicate members (dots) with their mean +- one standard deviation (thin bar)
    # and +- one standard error (thick bar).
    for i, g in enumerate(d["groups"]):
        ax.plot([i] * len(g["R_rim_cm"]), g["R_rim_cm"], "o", ms=4, alpha=0.5, color="C%d" % (i % 10))
        if "mean" in g:
            if "sd" in g:
                ax.errorbar([i + 0.2], [g["mean"]], yerr=[g["sd"]], fmt="none", ecolor="k", elinewidth=0.8, capsize=3)
                ax.errorbar([i + 0.2], [g["mean"]], yerr=[g["se"]], fmt="s", color="k", ms=4, elinewidth=2.5)
            else:
                ax.plot([i + 0.2], [g["mean"]], "s", color="k", ms=4)
    ax.set_xlim(-0.6, len(d["groups"]) - 0.2)
    ax.set_xticks(range(len(d["groups"])))
    ax.set_xticklabels(["%s\n(%d runs)" % (g["label"], len(g["R_rim_cm"])) for g in d["groups"]], fontsize=7)
    ax.set_ylabel("$R_{rim}$ [cm]")
    ax.set_title("Replicates: members, mean $\\pm$ sd (thin) and $\\pm$ se (thick)")


def main():
    data = json.load(open(sys.argv[1]))
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    {"scaling": scaling, "attenuation": attenuation, "peak-pressure": peak_pressure, "seismic": seismic, "sound-speed": sound_speed,
     "profile": profile, "tradeoff": tradeoff, "ensemble": ensemble}[data["figure"]](data, ax)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110, format=sys.argv[3] if len(sys.argv) > 3 else "png")


if __name__ == "__main__":
    main()
