"""Writes the bad inputs of tests/badinput/run.sh into DIR: a valid base packing in every
format (made with the standard library only), and, when h5py is importable, HDF5 files forged
from DIR/base.h5 (which run.sh makes with `granpack convert`).
Usage: make_inputs.py DIR text | make_inputs.py DIR h5"""
import math
import os
import sys

d, what = sys.argv[1], sys.argv[2]


def fcc(k=3, a=1.407):
    """4 k^3 spheres of radius 0.5 on an fcc lattice of constant a (a/sqrt2 < 1: overlaps)."""
    basis = [(0, 0, 0), (0.5, 0.5, 0), (0.5, 0, 0.5), (0, 0.5, 0.5)]
    r = []
    for i in range(k):
        for j in range(k):
            for l in range(k):
                for b in basis:
                    r.append(((i + b[0] + 0.1) * a, (j + b[1] + 0.1) * a, (l + b[2] + 0.1) * a))
    return r, k * a


def write(name, text):
    with open(os.path.join(d, name), "w") as f:
        f.write(text)


def xyz(r, L, R=None, pos=None, rad=None, n=None, lattice=None, vel=None):
    R = R or [0.5] * len(r)
    lines = [str(len(r) if n is None else n),
             'Lattice="%s" Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3 pbc="T T T" '
             "kappa=39000 mu=0.3" % (lattice or "%r 0 0 0 %r 0 0 0 %r" % (L, L, L))]
    for i, x in enumerate(r):
        p = pos if (pos is not None and i == 1) else "%r %r %r" % x
        q = rad if (rad is not None and i == 1) else repr(R[i])
        v = vel if (vel is not None and i == 1) else "0 0 0"
        lines.append("G %s %s %s" % (p, q, v))
    return "\n".join(lines) + "\n"


def dump(r, L, pos=None, rad=None, n=None, box=None, dup=False):
    lines = ["ITEM: TIMESTEP", "100", "ITEM: NUMBER OF ATOMS", str(len(r) if n is None else n),
             "ITEM: BOX BOUNDS pp pp pp"]
    lines += [box or "0 %r" % L] + ["0 %r" % L] * 2
    lines.append("ITEM: ATOMS id type x y z radius")
    for i, x in enumerate(r if n is None else r[:n]):
        p = pos if (pos is not None and i == 1) else "%r %r %r" % x
        q = rad if (rad is not None and i == 1) else "0.5"
        ident = 1 if (dup and i == 1) else i + 1
        lines.append("%d 1 %s %s" % (ident, p, q))
    return "\n".join(lines) + "\n"


def data(r, L, pos=None, diam=None, n=None, box=None, dup=False):
    lines = ["LAMMPS data file; granpack: kappa=39000 mu=0.3 nu=0.3 zeta=0.98 pressure_kPa=10", "",
             "%d atoms" % (len(r) if n is None else n), "1 atom types", "",
             box or "0 %r xlo xhi" % L, "0 %r ylo yhi" % L, "0 %r zlo zhi" % L, "",
             "Atoms # sphere", ""]
    for i, x in enumerate(r if n is None else r[:n]):
        p = pos if (pos is not None and i == 1) else "%r %r %r" % x
        q = diam if (diam is not None and i == 1) else "1"
        ident = 1 if (dup and i == 1) else i + 1
        lines.append("%d 1 %s 1.909859317102744 %s" % (ident, q, p))
    return "\n".join(lines) + "\n"


if what == "text":
    r, L = fcc()
    write("base.xyz", xyz(r, L))
    write("base.dump", dump(r, L))
    write("base.data", data(r, L))
    for ext, make in (("dump", dump), ("data", data)):
        write("pos_nan.%s" % ext, make(r, L, pos="nan 1 1"))
        write("pos_inf.%s" % ext, make(r, L, pos="1 inf 1"))
        write("pos_far.%s" % ext, make(r, L, pos="1 1 1e300"))
        write("n0.%s" % ext, make(r, L, n=0))
        write("dup_ids.%s" % ext, make(r, L, dup=True))
    write("R_inf.dump", dump(r, L, rad="inf"))
    write("R_huge.dump", dump(r, L, rad="1e300"))
    write("R_zero.dump", dump(r, L, rad="0"))
    write("R_neg.dump", dump(r, L, rad="-0.5"))
    write("box_tiny.dump", dump(r, L, box="0 1e-300"))
    write("box_overflow.dump", dump(r, L, box="-1e308 1e308"))
    write("truncated.dump", dump(r, L)[:700])
    write("diam_inf.data", data(r, L, diam="inf"))
    write("diam_huge.data", data(r, L, diam="1e300"))
    write("box_tiny.data", data(r, L, box="0 1e-300 xlo xhi"))
    write("pos_nan.xyz", xyz(r, L, pos="nan 1 1"))
    write("pos_far.xyz", xyz(r, L, pos="1 -1e300 1"))
    write("n0.xyz", xyz([], L, n=0))
    write("R_huge.xyz", xyz(r, L, rad="1e300"))
    write("R_inf.xyz", xyz(r, L, rad="inf"))
    write("lattice_inf.xyz", xyz(r, L, lattice="inf 0 0 0 4 0 0 0 4"))
    write("lattice_tiny.xyz", xyz(r, L, lattice="1e-300 0 0 0 4 0 0 0 4"))
    write("vel_nan.xyz", xyz(r, L, vel="0 nan 0"))
    write("not_hdf5.h5", "this is not an HDF5 file\n")
    sys.exit(0)

import h5py  # noqa: E402  (only for the HDF5 cases)
import numpy as np  # noqa: E402
import shutil  # noqa: E402

base = os.path.join(d, "base.h5")


def forge(name, edit):
    path = os.path.join(d, name)
    shutil.copy(base, path)
    with h5py.File(path, "r+") as f:
        edit(f)


def set_attr(obj, name, value):
    def edit(f):
        del f[obj].attrs[name]
        f[obj].attrs[name] = value
    return edit


def set_dataset(name, value):
    def edit(f):
        del f[name]
        f[name] = value
    return edit


def set_value(name, index, value):
    def edit(f):
        a = f[name][()]
        a.flat[index] = value
        f[name][...] = a
    return edit


n = 108
forge("kappa_array.h5", set_attr("material", "kappa", np.full(1000, 39000.0)))
forge("time_array.h5", set_attr("/", "time", np.zeros(8000)))
forge("format_array.h5", set_attr("/", "format", np.array([b"granpack-packing"] * 3)))
forge("kappa_string.h5", set_attr("material", "kappa", "39000"))
forge("steps_float.h5", set_attr("/", "steps", 12.7))
forge("stage_float.h5", set_attr("progress", "stage", 1.5))
forge("seed_float.h5", set_attr("/", "seed", 3.0))
forge("radius_rank3.h5", set_dataset("particles/radius", np.full((n, 1, 1), 0.5)))
forge("position_rank3.h5", set_dataset("particles/position", np.zeros((n, 3, 2))))
forge("position_cols4.h5", set_dataset("particles/position", np.zeros((n, 4))))
forge("velocity_rows.h5", set_dataset("particles/velocity", np.zeros((n - 1, 3))))
forge("pairs_float.h5", set_dataset("contacts/pairs", np.array([[0.6, 1.2]])))
forge("pos_nan.h5", set_value("particles/position", 4, np.nan))
forge("pos_inf.h5", set_value("particles/position", 0, -np.inf))
forge("pos_far.h5", set_value("particles/position", 5, 1e300))
forge("vel_nan.h5", set_value("particles/velocity", 3, np.nan))
forge("omega_inf.h5", set_value("particles/angular_velocity", 3, np.inf))
forge("L_inf.h5", set_value("cell/L", 0, np.inf))
forge("L_tiny.h5", set_value("cell/L", 1, 1e-300))
forge("L_neg.h5", set_value("cell/L", 2, -4.0))
forge("L_nan.h5", set_value("cell/L", 2, np.nan))
forge("R_inf.h5", set_value("particles/radius", 7, np.inf))
forge("R_huge.h5", set_value("particles/radius", 7, 1e300))
forge("R_zero.h5", set_value("particles/radius", 7, 0.0))
forge("kappa_nan.h5", set_attr("material", "kappa", np.nan))
forge("mu_neg.h5", set_attr("material", "mu", -0.3))
forge("zeta_inf.h5", set_attr("material", "zeta", np.inf))


def empty(f):
    for name in ("particles/position", "particles/velocity", "particles/angular_velocity"):
        del f[name]
        f[name] = np.zeros((0, 3))
    del f["particles/radius"]
    f["particles/radius"] = np.zeros(0)
    for name in ("contacts/tangential_force", "contacts/normal"):
        del f[name]
        f[name] = np.zeros((0, 3))
    for name in ("contacts/normal_force", "contacts/deflection"):
        del f[name]
        f[name] = np.zeros(0)
    del f["contacts/pairs"]
    f["contacts/pairs"] = np.zeros((0, 2), dtype=np.int32)


def scale(c):
    """Positions and cell times c: the stored contacts no longer match the geometry."""
    def edit(f):
        f["particles/position"][...] = f["particles/position"][()] * c
        f["cell/L"][...] = f["cell/L"][()] * c
    return edit


def one_point(f):
    """Every sphere at the same point (defect 7: z = 6.04 was reported from stored contacts)."""
    f["particles/position"][...] = np.ones_like(f["particles/position"][()])


def moved(f):
    """One sphere moved by 0.002 a: its stored contacts disagree with the positions."""
    r = f["particles/position"][()]
    r[0, 0] += 0.002
    f["particles/position"][...] = r


forge("squeezed.h5", scale(0.8))
forge("crushed.h5", scale(0.6))
forge("one_point.h5", one_point)
forge("contacts_moved.h5", moved)
forge("n0.h5", empty)
forge("no_position.h5", lambda f: f.__delitem__("particles/position"))
forge("pairs_range.h5", set_value("contacts/pairs", 1, 100000))
forge("normal_force_nan.h5", set_value("contacts/normal_force", 0, np.nan))
with open(base, "rb") as f:
    raw = f.read()
with open(os.path.join(d, "truncated.h5"), "wb") as f:
    f.write(raw[: len(raw) // 2])
