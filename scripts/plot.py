#!/usr/bin/python3
# scripts/ owns the helper programs of granpack: this one draws the figures of `granpack plot`.
# It reads only the analysis JSON (docs/ANALYSIS.md) and calls matplotlib, never granpack.
"""Figures of a granpack analysis report (granpack analyze --json --curves, or granpack plot).

Writes into --out: P_f.png (normal force distribution, f = N/<N>, linear and log scale),
g_r.png (pair correlation, treatments I and III), z_h.png (gap-dependent coordination z(h)
with its power-law fit B + A h^beta), coordination.png (fraction x_k of spheres with k backbone
contacts, k = 0: rattlers). A report of several samples ("samples": [...]) draws one curve per
sample. Exit status: 0 done, 2 the report lacks the curves, 3 matplotlib is missing.
"""
import argparse
import json
import os
import sys


def label_of(sample, k, count):
    name = sample.get("file")
    if name:
        return os.path.basename(str(name))
    return "sample %d" % k if count > 1 else None


def has_curves(s):
    return ("P_f" in s.get("forces", {}) and "pair_correlation" in s
            and "h" in s.get("z_h", {}).get("I", {}))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("report", help="analysis JSON with curves")
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--dpi", type=int, default=120)
    args = ap.parse_args(argv)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot.py: matplotlib is missing (Debian: apt-get install python3-matplotlib)",
              file=sys.stderr)
        return 3
    try:
        with open(args.report) as f:
            report = json.load(f)
    except (OSError, ValueError) as e:
        print("plot.py: %s: %s" % (args.report, e), file=sys.stderr)
        return 2
    samples = report["samples"] if "samples" in report else [report]
    samples = [s for s in samples if has_curves(s)]
    if not samples:
        print("plot.py: %s has no curves: run granpack analyze --json --curves, or give "
              "granpack plot the packing file" % args.report, file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    count = len(samples)
    written = []

    def save(fig, name):
        path = os.path.join(args.out, name)
        fig.tight_layout()
        fig.savefig(path, dpi=args.dpi)
        plt.close(fig)
        written.append(path)

    # P(f): the distribution of normal forces normalised by their mean.
    fig, (lin, log) = plt.subplots(1, 2, figsize=(9, 3.6))
    for k, s in enumerate(samples):
        pf = s["forces"]["P_f"]
        for ax in (lin, log):
            ax.step(pf["f"], pf["P"], where="mid", label=label_of(s, k, count))
    lin.set_xlabel("f = N / <N>")
    lin.set_ylabel("P(f)")
    log.set_xlabel("f = N / <N>")
    log.set_yscale("log")
    log.set_ylabel("P(f)")
    lin.set_title("normal force distribution")
    if count > 1:
        lin.legend(fontsize="small")
    save(fig, "P_f.png")

    # g(r): all spheres (I) and the backbone (III).
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, s in enumerate(samples):
        for name, style in (("I", "-"), ("III", "--")):
            g = s["pair_correlation"].get(name)
            if not g:
                continue
            lab = label_of(s, k, count)
            ax.plot(g["r"], g["g"], style, lw=1,
                    label=("%s, %s" % (lab, name)) if lab else "treatment " + name)
    ax.axhline(1.0, color="grey", lw=0.5)
    ax.set_xlabel("r / a")
    ax.set_ylabel("g(r)")
    ax.set_title("pair correlation")
    ax.legend(fontsize="small")
    save(fig, "g_r.png")

    # Partial g_ab(r) of a mixture (2-4 radii), treatment I, one panel per sample: log axis so
    # that the contact peaks (tens) and the tail (about 1) are both read.
    mixed = [s for s in samples if "species" in s["pair_correlation"].get("I", {})]
    for k, s in enumerate(mixed):
        g = s["pair_correlation"]["I"]
        sp = g["species"]
        fig, ax = plt.subplots(figsize=(6, 4))
        styles = [("tab:blue", "-"), ("tab:orange", "--"), ("tab:green", "-."),
                  ("tab:red", ":"), ("tab:purple", "-"), ("tab:brown", "--"),
                  ("tab:pink", "-."), ("tab:gray", ":"), ("tab:olive", "-"), ("tab:cyan", "--")]
        for q, part in enumerate(sp["partials"]):
            ra, rb = sp["radii"][part["a"]], sp["radii"][part["b"]]
            vals = [(r, v) for r, v in zip(g["r"], part["g"]) if v > 0]
            if not vals:
                continue
            colour, ls = styles[q % len(styles)]
            ax.plot([r for r, _ in vals], [v for _, v in vals], ls, color=colour, lw=1,
                    label="d = %.3g with d = %.3g" % (2 * ra, 2 * rb))
        ax.axhline(1.0, color="grey", lw=0.5)
        ax.set_yscale("log")
        ax.set_xlabel("r / a (a: number-mean diameter)")
        ax.set_ylabel("g_ab(r)")
        lab = label_of(s, k, len(mixed))
        ax.set_title("partial pair correlations" + (" (%s)" % lab if lab else ""))
        ax.legend(fontsize="small")
        save(fig, "g_r_species.png" if len(mixed) == 1 else "g_r_species_%d.png" % (k + 1))

    # z(h): coordination counting gaps below h, with the fitted power law.
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, s in enumerate(samples):
        for name, marker in (("I", "o"), ("III", "s")):
            zh = s["z_h"].get(name)
            if not zh or "h" not in zh:
                continue
            lab = label_of(s, k, count)
            line, = ax.plot(zh["h"], zh["z"], marker, ms=3,
                            label=("%s, %s" % (lab, name)) if lab else "treatment " + name)
            fit = zh.get("fit", {})
            if fit.get("points", 0) and fit.get("A") is not None:
                hs = [h for h in zh["h"] if fit["h_lo"] <= h <= fit["h_hi"]]
                ax.plot(hs, [fit["B"] + fit["A"] * h ** fit["beta"] for h in hs], "-",
                        color=line.get_color(), lw=1,
                        label="fit %.3g + %.3g h^%.3g" % (fit["B"], fit["A"], fit["beta"]))
    ax.set_xscale("log")
    ax.set_xlabel("h / a")
    ax.set_ylabel("z(h)")
    ax.set_title("gap-dependent coordination")
    ax.legend(fontsize="small")
    save(fig, "z_h.png")

    # Coordination histogram: x_k, k = 0 the rattler fraction x0.
    fig, ax = plt.subplots(figsize=(6, 4))
    width = 0.8 / count
    for k, s in enumerate(samples):
        x = s["coordination"]["x_i"]
        ks = [i + (k - (count - 1) / 2) * width for i in range(len(x))]
        ax.bar(ks, x, width=width, label=label_of(s, k, count))
    ax.set_xlabel("k, backbone contacts (0: rattlers)")
    ax.set_ylabel("fraction of spheres x_k")
    ax.set_title("coordination, z = %.3f, x0 = %.3f" % (samples[0]["z"], samples[0]["x0"]))
    if count > 1:
        ax.legend(fontsize="small")
    save(fig, "coordination.png")

    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
