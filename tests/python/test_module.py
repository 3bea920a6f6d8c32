# tests/python: checks of the Python module, the command line's formats and the worked example.
# The module: arrays in and out, file round trips, errors, recipe keywords, analysis dicts.
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

import numpy as np  # noqa: E402
import granpack  # noqa: E402


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def raises(exc, fn, *args, **kw):
    try:
        fn(*args, **kw)
    except exc as e:
        return str(e)
    raise AssertionError("%s not raised by %s" % (exc.__name__, fn.__name__))


def main():
    work = common.workdir()
    p = granpack.load(common.packing_file(work))
    n = p.n
    check(n == 108 and len(p) == 108, "n")
    check(p.positions.shape == (n, 3) and p.radii.shape == (n,) and p.cell.shape == (3,), "shapes")
    check(p.parameters["n"] == 108, "parameters dict")
    c = p.contacts
    nc = len(c["pairs"])
    check(c["pairs"].shape == (nc, 2) and c["tangential_force"].shape == (nc, 3), "contact shapes")
    check(np.all(c["pairs"][:, 0] < c["pairs"][:, 1]), "pairs i < j")
    # Hertz: N = (2/3) kappa^1.5 sqrt(R*) h^1.5 with R* = 1/4 for equal spheres of diameter 1
    h = c["deflection"]
    hertz = (2.0 / 3.0) * p.kappa ** 1.5 * math.sqrt(0.25) * h ** 1.5
    loaded = c["normal_force"] > 0
    check(np.allclose(c["normal_force"][loaded], hertz[loaded], rtol=1e-6), "N is Hertz of h")

    # Round trips through every readable format keep the spheres and the cell exactly.
    for ext in ("h5", "data", "xyz", "dump"):
        path = os.path.join(work, "rt." + ext)
        granpack.save(p, path)
        q = granpack.load(path)
        tol = 0.0 if ext != "dump" else 1e-14 * p.cell.max()
        d = np.abs(q.positions - p.positions)
        d = np.minimum(d, p.cell - d)
        check(d.max() <= tol, "positions through %s: %g" % (ext, d.max()))
        check(np.array_equal(q.cell, p.cell) and np.array_equal(q.radii, p.radii), "cell " + ext)
        check(q.tangential_forces_known == (ext == "h5"), "tangential flag " + ext)
        if ext != "dump":
            check(np.array_equal(q.velocities, p.velocities), "velocities " + ext)
    # Elastic moduli: the same dict as `granpack moduli --json`; Voigt bounds the relaxed K1.
    mod = granpack.moduli(p)["moduli"]
    check(mod["solved"] and len(mod["K1"]["C"]) == 6, "moduli tensor")
    check(mod["K1"]["B"] < mod["K1_affine"]["B"] and mod["K1"]["G"] < mod["K1_affine"]["G"],
          "Voigt bounds the relaxed moduli")
    check(granpack.moduli(p, sliding=True)["moduli"]["sliding"], "moduli sliding option")
    imported = granpack.analyze(granpack.load(os.path.join(work, "rt.xyz")), curves=False)
    check(imported["forces"]["M_1"] is None, "M_1 is None without tangential forces")
    check(abs(imported["z"] - granpack.analyze(p, curves=False)["z"]) < 1e-12,
          "same backbone from the rebuilt contacts")
    granpack.save(p, os.path.join(work, "p.vtu"))
    check(open(os.path.join(work, "p.vtu")).read(5) == "<?xml", "vtu written")

    # Arrays in: constructor, setters, validation.
    L = np.array([6.0, 6.5, 7.0])
    rng = np.random.default_rng(1)
    pos = rng.uniform(0, 1, (50, 3)) * L
    q = granpack.Packing(pos + L, np.full(50, 0.5), L, mu=0.3)
    check(np.allclose(q.positions, pos, atol=1e-12), "positions wrapped into the cell")
    check(q.mu == 0.3 and len(q.contacts["pairs"]) == 0, "material, no contacts")
    q.rebuild_contacts()
    dist = [np.linalg.norm((pos[j] - pos[i]) - L * np.round((pos[j] - pos[i]) / L))
            for i in range(50) for j in range(i + 1, 50)]
    check(len(q.contacts["pairs"]) == sum(d < 1.0 for d in dist), "rebuilt contacts = overlaps")
    raises(ValueError, setattr, q, "radii", np.ones(3))
    raises(ValueError, granpack.Packing, np.zeros((4, 2)), np.ones(4), L)
    q.set_contacts(np.array([[3, 1]]), np.array([2.0]), np.array([[1.0, 0.0, 0.0]]))
    qc = q.contacts
    check(list(qc["pairs"][0]) == [1, 3] and qc["tangential_force"][0][0] == -1.0,
          "set_contacts stores i < j with T flipped")

    # Packings made in Python are checked where they enter, as files are.
    nan_q = p.copy()
    r = nan_q.positions
    r[3, 0] = np.nan
    nan_q.positions = r
    msg = raises(ValueError, granpack.analyze, nan_q)
    check("particles/position" in msg and "sphere 3" in msg, msg)
    piled = p.copy()
    piled.positions = np.ones((len(p), 3))
    msg = raises(ValueError, granpack.run_stage, piled, "hold", time=1.0)
    check("overlapping pairs" in msg or "overlap by" in msg, msg)

    # Files: errors name the file and the line.
    bad = os.path.join(work, "bad.xyz")
    with open(bad, "w") as f:
        f.write("2\nLattice=\"4 0 0 0 4 0 0 0 4\" Properties=species:S:1:pos:R:3:radius:R:1\n"
                "G 1 1 1 0.5\nG 2 2 0.5\n")
    msg = raises(granpack.FileError, granpack.load, bad)
    check("bad.xyz:4:" in msg, msg)
    check("extension" in raises(ValueError, granpack.save, p, os.path.join(work, "x.pdb")), "ext")

    # Recipes: keywords are the parameters of recipe_defaults; unknown ones are refused.
    d = granpack.recipe_defaults("D")
    check(d["mu"] == 0.3 and d["P_kPa"] == 1.0, "state D defaults")
    msg = raises(TypeError, granpack.run_recipe, "A", n=32, temperature=3)
    check("temperature" in msg and "seed" in msg, msg)
    raises(ValueError, granpack.run_recipe, "no_such_recipe")
    check("A" in granpack.recipes() and "D" in granpack.recipes(), "shipped recipes")
    check("threads" in d and d["threads"] == 1, "recipe_defaults lists every keyword")
    msg = raises(ValueError, granpack.run_stage, p.copy(), "equilibrate", wobble=1)
    check("wobble" in msg, msg)
    msg = raises(ValueError, granpack.run_stage, p.copy(), "hold", time=-1.0)
    check("'time'" in msg and "outside" in msg, msg)
    msg = raises(ValueError, granpack.run_recipe, "A", n=32, zeta=2.0)
    check("zeta" in msg, msg)
    # A list field from Python (pressure_path): refused when empty or negative, by name.
    for bad_path in ([], [10.0, -1.0]):
        msg = raises(ValueError, granpack.run_stage, p.copy(), "pressure_path", pressures=bad_path)
        check("'pressures'" in msg, msg)
    # Provenance: the stage records of the file, and the history made from them.
    check([s["kind"] for s in p.stages] == ["lattice", "melt", "to_md", "equilibrate"],
          "stage records %s" % p.stages)
    check(p.stages[1]["q6"] < p.stages[1]["q6_initial"], "melt record")
    check("recipe A: lattice" in p.recipe, p.recipe)
    # A stage from keywords (no TOML in between): hold at a fixed cell.
    held = p.copy()
    res = granpack.run_stage(held, "hold", time=0.5)
    check(np.array_equal(held.cell, p.cell), "hold keeps the cell")
    rec = held.stages[-1]
    check(rec["kind"] == "hold" and rec["md_steps"] > 0, "hold record %s" % rec)
    # Equilibrated at P = 1: held at its cell it keeps that pressure and stays in place.
    check(abs(rec["mean_pressure"] - 1.0) < 1e-3, "mean pressure held %g" % rec["mean_pressure"])
    check(np.abs(held.positions - p.positions).max() < 1e-3, "an equilibrium held stays put")
    check(res["md_steps"] == rec["md_steps"], "md steps reported")
    # A single stage: equilibrate a packing dilated by 2e-4 (the stress drops below P) back
    # to equilibrium at P = 1; it recovers its solid fraction.
    dilated = p.copy()
    dilated.cell = p.cell * 1.0002
    dilated.positions = p.positions * 1.0002
    res = granpack.equilibrate(dilated, "A")
    check(res["equilibrium"]["all_met"] and res["md_steps"] > 0, "re-equilibrated")
    check(abs(dilated.phi - p.phi) < 1e-3, "phi back: %g vs %g" % (dilated.phi, p.phi))

    crystal = granpack.fcc_lattice(3, 0.7, 0.0, 1)
    bo = granpack.bond_order(crystal, dc=1.4)
    check(np.allclose(bo["Q6"], 0.574524, atol=1e-5), "FCC local Q6")
    print("test_module: ok")


if __name__ == "__main__":
    main()
