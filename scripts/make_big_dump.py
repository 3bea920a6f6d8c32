#!/usr/bin/env python3
"""Make a large periodic packing for the scale measurements of docs/PERFORMANCE.md ("Scale").

A packing prepared by granpack (or any packing file granpack reads) is repeated K times along
each axis of its periodic cell, and the K^3 copies are written as one LAMMPS text dump
(`ITEM: ATOMS id type x y z radius`). The result is again a periodic packing in equilibrium:
a contact across a face of the new cell is the same pair of spheres, with the same overlap, as
a contact across the periodic boundary of the original cell, so every analysis of the big file
sees K^3 copies of the small one (the same coordination, forces and rattlers per sphere).

    scripts/make_big_dump.py OUT.dump                        # 10^6 spheres: bidisperse n = 1000, K = 10
    scripts/make_big_dump.py OUT.dump --copies 5             # 125 000 spheres
    scripts/make_big_dump.py OUT.dump --packing FILE.h5 --copies 4

Without --packing, `granpack prepare RECIPE --n N --seed S` makes the small packing first (about
a minute for the bidisperse recipe at n = 1000). The dump is written to OUT.dump.tmp and renamed,
and an existing OUT is refused unless --force is given. The file is not committed (10^6 spheres
are about 80 MB).
"""

import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np


def fail(msg):
    print(f"make_big_dump: {msg}", file=sys.stderr)
    sys.exit(2)


def read_dump(path):
    """The last snapshot of a LAMMPS text dump written by `granpack convert` (orthogonal box)."""
    with open(path) as f:
        lines = f.read().splitlines()
    try:
        n = int(lines[3].split()[0])
        lo, hi = [], []
        for k in range(3):
            a, b = lines[5 + k].split()[:2]
            lo.append(float(a))
            hi.append(float(b))
        cols = lines[8].split()[2:]
    except (IndexError, ValueError) as e:
        fail(f"{path}: not a LAMMPS dump as granpack writes it ({e})")
    need = ["x", "y", "z", "radius"]
    for c in need:
        if c not in cols:
            fail(f"{path}: ITEM: ATOMS has no '{c}' column")
    data = np.loadtxt(lines[9:9 + n], ndmin=2)
    if data.shape != (n, len(cols)):
        fail(f"{path}: expected {n} atom lines of {len(cols)} columns, got {data.shape}")
    x = data[:, [cols.index("x"), cols.index("y"), cols.index("z")]]
    R = data[:, cols.index("radius")]
    return np.array(lo), np.array(hi), x, R


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", help="the LAMMPS dump to write")
    ap.add_argument("--copies", type=int, default=10, help="K: copies along each axis (K^3 in all)")
    ap.add_argument("--packing", help="a packing file to repeat (else one is prepared)")
    ap.add_argument("--recipe", default="bidisperse", help="recipe prepared when --packing is not given")
    ap.add_argument("--n", type=int, default=1000, help="spheres of the prepared packing")
    ap.add_argument("--seed", type=int, default=1, help="seed of the prepared packing")
    ap.add_argument("--granpack", default=os.path.join(os.path.dirname(__file__), "..", "build", "granpack"),
                    help="the granpack binary (default build/granpack)")
    ap.add_argument("--force", action="store_true", help="overwrite OUT if it exists")
    a = ap.parse_args()
    if not 1 <= a.copies <= 40:
        fail(f"--copies {a.copies}: must be in [1, 40]")
    if os.path.exists(a.out) and not a.force:
        fail(f"{a.out} exists (give --force to overwrite it)")
    if a.packing and os.path.abspath(a.packing) == os.path.abspath(a.out):
        fail("OUT is the input packing")

    with tempfile.TemporaryDirectory() as tmp:
        small = a.packing
        if not small:
            small = os.path.join(tmp, "small.h5")
            subprocess.run([a.granpack, "prepare", a.recipe, "--n", str(a.n), "--seed", str(a.seed),
                            "--out", small], check=True)
        dump = os.path.join(tmp, "small.dump")
        subprocess.run([a.granpack, "convert", small, dump, "--to", "lammps-dump"], check=True,
                       stdout=subprocess.DEVNULL)
        lo, hi, x, R = read_dump(dump)

    K = a.copies
    L = hi - lo
    n = len(R)
    shifts = np.array([(i, j, k) for i in range(K) for j in range(K) for k in range(K)], dtype=float)
    big_x = (x[None, :, :] - lo + shifts[:, None, :] * L).reshape(-1, 3)
    big_R = np.tile(R, K ** 3)
    N = len(big_R)
    ids = np.arange(1, N + 1)
    tmp_out = a.out + ".tmp"
    with open(tmp_out, "w") as f:
        f.write("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n%d\nITEM: BOX BOUNDS pp pp pp\n" % N)
        for ax in range(3):
            f.write("0 %.17g\n" % (K * L[ax]))
        f.write("ITEM: ATOMS id type x y z radius\n")
        table = np.column_stack([ids, np.ones(N), big_x, big_R])
        np.savetxt(f, table, fmt=["%d", "%d", "%.17g", "%.17g", "%.17g", "%.17g"])
    os.replace(tmp_out, a.out)
    print(f"{a.out}: {N} spheres ({K}^3 copies of {n}), cell {K * L[0]:.6g} x {K * L[1]:.6g} x {K * L[2]:.6g}")


if __name__ == "__main__":
    main()
