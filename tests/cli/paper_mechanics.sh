#!/usr/bin/env bash
# End-to-end: `granpack paper --mechanics` adds the pressure cycle of A (cycle_A: 10 kPa ->
# 10 MPa -> 10 kPa) on the study's A sample, and the report its mechanics: mechanics.json, the
# figures, the section of report.md. The series read from the HDF5 file and from the analysis
# must be the same, and the physics of a compression hold: on the way up Phi and B grow with P,
# the relaxed moduli stay below their Voigt (affine) estimates, and the cycle ends where it began.
set -euo pipefail
gp="$1"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$gp" paper --mechanics --n 108 --samples 1 --states A --no-rigidity --out "$out" 2> "$out/log" \
  || { tail -20 "$out/log"; exit 1; }
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys
import h5py
out = sys.argv[1]
r = json.load(open(os.path.join(out, "results.json")))
assert set(r["states"]) == {"A", "cycle_A"}, list(r["states"])
m = json.load(open(os.path.join(out, "mechanics.json")))["states"]
assert list(m) == ["cycle_A"], list(m)
c = m["cycle_A"]
steps = c["steps"]
P = [s["P_kPa"] for s in steps]
assert P == [10, 30, 100, 300, 1000, 3000, 10000, 3000, 1000, 300, 100, 30, 10], P
top = c["top_step"]
assert top == 6 and [s["branch"] for s in steps].count("up") == 7
val = lambda k, i: steps[i][k]["mean"]
for i in range(1, top + 1):  # the way up: denser and stiffer at every step
    assert val("phi", i) > val("phi", i - 1), (i, val("phi", i), val("phi", i - 1))
    assert val("B_MPa", i) > val("B_MPa", i - 1), (i, val("B_MPa", i), val("B_MPa", i - 1))
for i in range(len(steps)):
    # The non-affine relaxation lowers the energy: below the affine (Voigt) estimate.
    assert val("B_MPa", i) <= val("B_voigt_MPa", i) * (1 + 1e-9), i
    assert val("G_MPa", i) <= val("G_voigt_MPa", i) * (1 + 1e-9), i
    assert 0 < val("G_over_B", i) < 1.5, (i, val("G_over_B", i))
# Hertz: over three decades B grows, slower than P (1/3 at a fixed network).
assert 0.2 < c["hertz"]["B_exponent_down"] < 0.7, c["hertz"]
assert abs(val("phi", len(steps) - 1) - val("phi", 0)) < 0.01, (val("phi", -1), val("phi", 0))
# The same series in the sample's HDF5 file and in its analysis.
f = h5py.File(os.path.join(out, "cycle_A", "s1.h5"), "r")
s = f["series/0"]
cols = s.attrs["columns"]
cols = (cols.decode() if isinstance(cols, bytes) else cols).split()
a = json.load(open(os.path.join(out, "cycle_A", "s1.json")))["series"][0]["columns"]
for k in ("P_kPa", "phi", "z_star", "x0", "B", "G", "B_voigt", "G_voigt"):
    assert k in cols, k
    assert list(s[k][:]) == a[k], k
assert [x["phi"]["mean"] for x in steps] == a["phi"]
rep = open(os.path.join(out, "report.md")).read()
assert "## Mechanics: pressure cycles" in rep and "| cycle_A | 1 |" in rep, rep[-2000:]
for fig in ("mech_state.png", "mech_moduli.png", "mech_hertz.png", "mech_z.png", "mech_voigt.png",
            "mech_indeterminacy.png"):
    assert os.path.getsize(os.path.join(out, fig)) > 1000, fig
    assert fig in rep, fig
PY
# A state without a cycle is refused by name.
set +e
"$gp" paper --mechanics --n 108 --samples 1 --states B --out "$out/none" > "$out/none.log" 2>&1
rc=$?
set -e
[ "$rc" = 2 ] && grep -q -- "--mechanics: no state" "$out/none.log" \
  || { echo "--mechanics without a cycle: rc $rc"; cat "$out/none.log"; exit 1; }
echo ok
