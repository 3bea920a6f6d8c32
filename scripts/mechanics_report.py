#!/usr/bin/python3
"""The mechanics of a study (`granpack paper --mechanics`; companion papers II and III):
from the per-sample analyses DIR/<state>/s<k>.json of the states made by a pressure_path stage
(their `series`, docs/FORMAT.md), write DIR/mechanics.json, the figures DIR/mech_*.png and the
section "Mechanics: pressure cycles" appended to DIR/report.md (written before by
paper_report.py; created when missing). Usage: mechanics_report.py DIR."""
import glob
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out = sys.argv[1]
COLOURS = ["tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown"]
MARKERS = ["o", "s", "^", "D", "v", "P"]
# Per-step quantities: the series columns (B, G and their Voigt estimates in units of P), and
# from each step's report the moduli in units of the mean normal contact stiffness <K_N> / a
# and the Reuss estimates.
COLUMNS = ["P_kPa", "phi", "z", "z_star", "x0", "n_contacts", "contacts_lost", "contacts_gained",
           "B", "G", "B_voigt", "G_voigt", "mean_N"]
REPORT_KEYS = ["B_a_over_KN", "G_a_over_KN", "B_reuss", "G_reuss", "mean_KN", "sliding_contacts",
               "contacts"]


def path_series(report):
    for s in report.get("series", []):
        if s.get("kind") == "pressure_path" and s.get("steps", 0) > 0:
            return s
    return None


def load_samples():
    """{state: [per-sample list of step dicts]} for every state whose analyses hold a path."""
    by_state = {}
    for f in sorted(glob.glob(os.path.join(out, "*", "s*.json"))):
        if f.endswith(".wall.json"):
            continue
        try:
            r = json.load(open(f))
        except (OSError, ValueError):
            continue
        s = path_series(r) if isinstance(r, dict) else None
        if s is None or not isinstance(r.get("state"), str):
            continue
        cols, reps = s["columns"], s.get("reports", [])
        steps = []
        for k in range(s["steps"]):
            st = {c: float(cols[c][k]) for c in COLUMNS if c in cols}
            mod = reps[k].get("moduli", {}) if k < len(reps) else {}
            solved = bool(mod.get("solved")) and st.get("B", 0.0) > 0.0
            for c in ("B", "G", "B_voigt", "G_voigt"):
                if not solved:
                    st[c] = None
            for c in REPORT_KEYS:
                v = mod.get(c)
                st[c] = float(v) if solved and isinstance(v, (int, float)) else None
            st["mu"] = r.get("mu")
            steps.append(st)
        by_state.setdefault(r["state"], []).append(steps)
    return by_state


def stats(values):
    v = [x for x in values if x is not None and math.isfinite(x)]
    if not v:
        return None
    m = sum(v) / len(v)
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    return {"mean": m, "std": s, "samples": len(v)}


def derived(st):
    """Quantities computed from one step: moduli in MPa, ratios, the force indeterminacy."""
    P = st["P_kPa"]
    d = {}
    for c in ("B", "G", "B_voigt", "G_voigt"):
        d[c + "_MPa"] = st[c] * P / 1000.0 if st[c] is not None else None
    ok = st["B"] is not None and st["B"] > 0
    d["G_over_B"] = st["G"] / st["B"] if ok else None
    d["B_over_B_voigt"] = st["B"] / st["B_voigt"] if ok and st["B_voigt"] else None
    d["G_over_G_voigt"] = st["G"] / st["G_voigt"] if ok and st["G_voigt"] else None
    d["B_over_B_reuss"] = st["B"] / st["B_reuss"] if ok and st["B_reuss"] else None
    d["G_over_G_reuss"] = st["G"] / st["G_reuss"] if ok and st["G_reuss"] else None
    # Degree of force indeterminacy per backbone sphere, from the backbone coordination alone
    # (mechanisms neglected): unknowns per sphere z*/2 (frictionless) or 3 z*/2 (frictional)
    # minus the 3 or 6 equilibrium equations.
    mu = st.get("mu")
    frictional = mu not in (None, 0, 0.0)
    d["indeterminacy"] = 1.5 * st["z_star"] - 6.0 if frictional else 0.5 * st["z_star"] - 3.0
    return d


def aggregate(samples):
    n = min(len(s) for s in samples)
    keys = COLUMNS + REPORT_KEYS
    steps = []
    P = [samples[0][k]["P_kPa"] for k in range(n)]
    top = max(range(n), key=lambda k: P[k])
    for k in range(n):
        row = {"P_kPa": P[k], "branch": "up" if k <= top else "down"}
        per = [dict(s[k], **derived(s[k])) for s in samples]
        for key in keys + list(derived(samples[0][k]).keys()):
            if key == "P_kPa":
                continue
            row[key] = stats([p.get(key) for p in per])
        steps.append(row)
    return steps, top


def fit_exponent(P, y):
    pts = [(math.log(p), math.log(v)) for p, v in zip(P, y) if v is not None and v > 0]
    if len(pts) < 2:
        return None
    mx = sum(a for a, _ in pts) / len(pts)
    my = sum(b for _, b in pts) / len(pts)
    sxx = sum((a - mx) ** 2 for a, _ in pts)
    return sum((a - mx) * (b - my) for a, b in pts) / sxx if sxx > 0 else None


def mean(e):
    return e["mean"] if e else None


def fmt(e, scale=1.0, digits=3):
    if e is None:
        return "-"
    return f"{e['mean'] * scale:.{digits}f} ± {e['std'] * scale:.{digits}f}"


def num(v, digits=3):
    return "-" if v is None else f"{v:.{digits}f}"


by_state = load_samples()
states = sorted(by_state)
result = {"states": {}}
lines = ["", "## Mechanics: pressure cycles (companion papers II and III)", ""]
if not states:
    lines.append("No sample of this study holds a pressure_path series: run `granpack paper "
                 "--mechanics`.")
for s in states:
    steps, top = aggregate(by_state[s])
    up = steps[:top + 1]
    down = steps[top:]
    P_up = [r["P_kPa"] for r in up]
    P_dn = [r["P_kPa"] for r in down]
    hertz = {
        "B_exponent_up": fit_exponent(P_up, [mean(r["B_MPa"]) for r in up]),
        "B_exponent_down": fit_exponent(P_dn, [mean(r["B_MPa"]) for r in down]),
        "G_exponent_up": fit_exponent(P_up, [mean(r["G_MPa"]) for r in up]),
        "G_exponent_down": fit_exponent(P_dn, [mean(r["G_MPa"]) for r in down]),
        "B_over_KN_exponent_down": fit_exponent(P_dn, [mean(r["B_a_over_KN"]) for r in down]),
        "P_range_kPa": [min(P_up), max(P_up)],
    }
    cycle = {}
    for key in ("phi", "z_star", "x0", "n_contacts"):
        diffs = [smp[-1][key] - smp[0][key] for smp in by_state[s]]
        cycle["delta_" + key] = stats(diffs)
    cycle["contacts_lost_over_cycle_per_initial_contact"] = stats(
        [sum(st["contacts_lost"] for st in smp[1:]) / smp[0]["n_contacts"]
         for smp in by_state[s] if smp[0]["n_contacts"] > 0])
    cycle["contacts_lost_down_branch_per_top_contact"] = stats(
        [sum(st["contacts_lost"] for st in smp[top + 1:]) / smp[top]["n_contacts"]
         for smp in by_state[s] if smp[top]["n_contacts"] > 0])
    result["states"][s] = {"samples": len(by_state[s]), "mu": by_state[s][0][0].get("mu"),
                           "steps": steps, "top_step": top, "hertz": hertz, "cycle": cycle}

with open(os.path.join(out, "mechanics.json"), "w") as f:
    json.dump(result, f, indent=1)

figs = []


def style(i):
    return COLOURS[i % len(COLOURS)], MARKERS[i % len(MARKERS)]


def branch_plot(ax, i, s, key, scale=1.0, label=True):
    """One state's up branch (filled markers, solid) and down branch (open, dashed)."""
    d = result["states"][s]
    c, m = style(i)
    top = d["top_step"]
    for name, rows, kw in (("up", d["steps"][:top + 1], {"ls": "-", "mfc": c}),
                           ("down", d["steps"][top:], {"ls": "--", "mfc": "white"})):
        pts = [(r["P_kPa"], r[key]) for r in rows if r[key] is not None]
        if not pts:
            continue
        ax.errorbar([p for p, _ in pts], [e["mean"] * scale for _, e in pts],
                    yerr=[e["std"] * scale for _, e in pts], color=c, marker=m, capsize=2,
                    label=f"{s} {name}" if label else None, **kw)


def save(fig, name, title):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=120)
    plt.close(fig)
    figs.append((title, name))


if states:
    # State variables against P.
    def against_P(axes, panels, log_y):
        """One panel per (key, label, scale): every state's up and down branches against P."""
        for ax, (key, ylabel, scale) in zip(axes, panels):
            for i, s in enumerate(states):
                branch_plot(ax, i, s, key, scale)
            ax.set_xscale("log")
            if log_y:
                ax.set_yscale("log")
            ax.set_xlabel("P (kPa)")
            ax.set_ylabel(ylabel)
        axes[0].legend(fontsize=8)

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    against_P(axes, (("phi", "Φ", 1.0), ("z_star", "z*", 1.0), ("x0", "x0 (%)", 100.0)), False)
    save(fig, "mech_state.png", "Φ, z*, x0 against P (up: filled, solid; down: open, dashed)")

    # Moduli against P, with the Hertz line.
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    against_P(axes, (("B_MPa", "B (MPa)", 1.0), ("G_MPa", "G (MPa)", 1.0)), True)
    save(fig, "mech_moduli.png", "B and G against P (static K1 + K2 tensor, contacts elastic)")

    # Hertz scaling: B ∝ P^(1/3) at a fixed network, and B a / <K_N> (constant at a fixed
    # network, whatever the contact law's scaling).
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    Pall = [r["P_kPa"] for s in states for r in result["states"][s]["steps"]]
    for i, s in enumerate(states):
        branch_plot(axes[0], i, s, "B_MPa")
        branch_plot(axes[1], i, s, "B_a_over_KN", label=False)
    ref = [(r["P_kPa"], r["B_MPa"]["mean"]) for s in states
           for r in result["states"][s]["steps"][result["states"][s]["top_step"]:]
           if r["B_MPa"]]
    if ref:
        p0, b0 = max(ref)
        lo, hi = min(Pall), max(Pall)
        xs = [lo * (hi / lo) ** (k / 20) for k in range(21)]
        axes[0].plot(xs, [b0 * (x / p0) ** (1 / 3) for x in xs], "k:", lw=2,
                     label=f"∝ P^(1/3), {lo:g}–{hi:g} kPa")
    for ax, ylabel in ((axes[0], "B (MPa)"), (axes[1], "B a / <K_N>")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("P (kPa)")
        ax.set_ylabel(ylabel)
    axes[0].legend(fontsize=8)
    save(fig, "mech_hertz.png", "Hertz scaling: B against P with the P^(1/3) line (through the "
         "top point of the states' down branches), and B a / <K_N>")

    # G/B against z*, and the moduli over <K_N> against z* and against Φ.
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for i, s in enumerate(states):
        c, m = style(i)
        rows = result["states"][s]["steps"]
        top = result["states"][s]["top_step"]
        for name, sel, mfc in (("up", rows[:top + 1], c), ("down", rows[top + 1:], "white")):
            for ax, xk, yk in ((axes[0], "z_star", "G_over_B"), (axes[1], "z_star", "G_a_over_KN"),
                               (axes[2], "phi", "G_a_over_KN")):
                pts = [(r[xk]["mean"], r[yk]["mean"]) for r in sel if r[xk] and r[yk]]
                if pts:
                    ax.plot([x for x, _ in pts], [y for _, y in pts], ls="none", marker=m,
                            color=c, mfc=mfc, label=f"{s} {name}")
    for ax, xl, yl in ((axes[0], "z*", "G / B"), (axes[1], "z*", "G a / <K_N>"),
                       (axes[2], "Φ", "G a / <K_N>")):
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_yscale("log")
    axes[0].legend(fontsize=8)
    save(fig, "mech_z.png", "G/B against z*; G a/<K_N> against z* and against Φ (every step)")

    # B and G against their Voigt estimates.
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, key, vkey, name in ((axes[0], "B_MPa", "B_voigt_MPa", "B"),
                                (axes[1], "G_MPa", "G_voigt_MPa", "G")):
        allv = []
        for i, s in enumerate(states):
            c, m = style(i)
            rows = result["states"][s]["steps"]
            pts = [(r[vkey]["mean"], r[key]["mean"]) for r in rows if r[key] and r[vkey]]
            allv += [v for p in pts for v in p]
            ax.plot([x for x, _ in pts], [y for _, y in pts], ls="none", marker=m, color=c,
                    label=s)
        if allv:
            lo, hi = min(allv), max(allv)
            ax.plot([lo, hi], [lo, hi], "k--", label="= Voigt")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(f"{name} Voigt (MPa)")
        ax.set_ylabel(f"{name} (MPa)")
        ax.legend(fontsize=8)
    save(fig, "mech_voigt.png", "B and G against their Voigt (affine) estimates, every step")

    # G/G_Voigt and G a/<K_N> against the degree of force indeterminacy.
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for i, s in enumerate(states):
        c, m = style(i)
        rows = result["states"][s]["steps"]
        for ax, yk in ((axes[0], "G_over_G_voigt"), (axes[1], "G_a_over_KN")):
            pts = [(r["indeterminacy"]["mean"], r[yk]["mean"]) for r in rows
                   if r["indeterminacy"] and r[yk]]
            ax.plot([x for x, _ in pts], [y for _, y in pts], ls="none", marker=m, color=c,
                    label=s)
    for ax, yl in ((axes[0], "G / G_Voigt"), (axes[1], "G a / <K_N>")):
        ax.set_xlabel("force indeterminacy per backbone sphere (3z*/2 − 6, or z*/2 − 3 at μ = 0)")
        ax.set_ylabel(yl)
        ax.set_yscale("log")
        ax.legend(fontsize=8)
    save(fig, "mech_indeterminacy.png", "G/G_Voigt and G a/<K_N> against the force indeterminacy")

# Tables.
if states:
    lines += ["Every state of the study made by a `pressure_path` stage (the cycle recipes), "
              "mean ± sample std over its samples (number in the first table). Moduli: the "
              "static K1 + K2 tensor of the backbone (docs/ANALYSIS.md), contacts at the Coulomb "
              "limit elastic; B_V, G_V the Voigt (affine) estimates; <K_N> the mean normal "
              "contact stiffness. mechanics.json holds every step.", "",
              "| state | samples | μ | step | P kPa | branch | Φ | z* | x0 % | B MPa | G MPa | "
              "B/B_V | G/G_V | G/B | G a/<K_N> |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in states:
        d = result["states"][s]
        for k, r in enumerate(d["steps"]):
            lines.append(
                f"| {s} | {d['samples']} | {d['mu']} | {k + 1} | {r['P_kPa']:g} | {r['branch']} | "
                f"{fmt(r['phi'], 1, 4)} | {fmt(r['z_star'])} | {fmt(r['x0'], 100, 2)} | "
                f"{fmt(r['B_MPa'], 1, 1)} | {fmt(r['G_MPa'], 1, 1)} | "
                f"{fmt(r['B_over_B_voigt'])} | {fmt(r['G_over_G_voigt'])} | "
                f"{fmt(r['G_over_B'])} | {fmt(r['G_a_over_KN'], 1, 4)} |")
    lines += ["", "### Over the cycle and the Hertz scaling", "",
              "Δ: last step minus first (both at the lowest pressure). Lost contacts: the "
              "contacts lost step by step over the whole cycle per contact of the first step, "
              "and over the down branch per contact at the top. Exponents: least squares of "
              "log B (log G) against log P over the branch (range in kPa); at a fixed contact "
              "network Hertz contacts give 1/3, and B a/<K_N> a constant (exponent 0).", "",
              "| state | ΔΦ | Δz* | Δx0 % | lost / initial contact | lost on the way down / top "
              "contact | B exponent up | B exponent down | G exponent up | G exponent down | "
              "B a/<K_N> exponent down | range kPa |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in states:
        d = result["states"][s]
        c, h = d["cycle"], d["hertz"]
        lines.append(
            f"| {s} | {fmt(c['delta_phi'], 1, 4)} | {fmt(c['delta_z_star'])} | "
            f"{fmt(c['delta_x0'], 100, 2)} | "
            f"{fmt(c['contacts_lost_over_cycle_per_initial_contact'])} | "
            f"{fmt(c['contacts_lost_down_branch_per_top_contact'])} | "
            f"{num(h['B_exponent_up'])} | {num(h['B_exponent_down'])} | "
            f"{num(h['G_exponent_up'])} | {num(h['G_exponent_down'])} | "
            f"{num(h['B_over_KN_exponent_down'])} | "
            f"{h['P_range_kPa'][0]:g}–{h['P_range_kPa'][1]:g} |")
    lines += ["", "### Figures of the mechanics", ""]
    for title, f in figs:
        lines += [f"#### {title}", "", f"![{title}]({f})", ""]

with open(os.path.join(out, "report.md"), "a") as f:
    f.write("\n".join(lines) + "\n")
