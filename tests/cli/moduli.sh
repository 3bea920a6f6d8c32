#!/usr/bin/env bash
# `granpack moduli` end to end on the shipped fixture (tests/data/format1_C32.h5, a frictional
# packing of 32 spheres): the JSON has the tensor and its projections, the Voigt estimates bound
# the relaxed moduli, --sliding runs, and bad input exits 2 naming the file.
# Usage: moduli.sh GRANPACK_BINARY SOURCE_DIR
set -euo pipefail
G="$1"
F="$2/tests/data/format1_C32.h5"
W="$(mktemp -d)"
trap 'rm -rf "$W"' EXIT
"$G" moduli "$F" --json >"$W/m.json"
"$G" moduli "$F" --json --sliding >"$W/s.json"
"$G" moduli "$F" >"$W/m.txt"
grep -q "Voigt (affine)" "$W/m.txt"
/usr/bin/python3 - "$W/m.json" "$W/s.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["moduli"]
s = json.load(open(sys.argv[2]))["moduli"]
assert m["solved"] and m["frictional"] and not m["sliding"] and s["sliding"], m
C = m["K1"]["C"]
assert len(C) == 6 and all(len(r) == 6 for r in C)
# Voigt average projections recomputed from the printed tensor.
B = (C[0][0] + C[1][1] + C[2][2] + 2 * (C[0][1] + C[0][2] + C[1][2])) / 9
G = (C[0][0] + C[1][1] + C[2][2] - (C[0][1] + C[0][2] + C[1][2]) + 3 * (C[3][3] + C[4][4] + C[5][5])) / 15
assert abs(B - m["K1"]["B"]) < 1e-9 * B and abs(G - m["K1"]["G"]) < 1e-9 * G
assert m["K1"]["B"] < m["K1_affine"]["B"] and m["K1"]["G"] < m["K1_affine"]["G"]
assert 0 < m["G_over_G_voigt"] < 1 and 0 < m["B_over_B_voigt"] < 1
assert abs(m["B_MPa"] - m["B"] * m["pressure_kPa"] / 1000) < 1e-9 * m["B_MPa"]
PY
rc=0; "$G" moduli "$W/none.h5" 2>"$W/err" || rc=$?
[[ $rc == 2 ]] && grep -q "none.h5" "$W/err"
echo "not hdf5" >"$W/bad.h5"
rc=0; "$G" moduli "$W/bad.h5" 2>"$W/err" || rc=$?
[[ $rc == 2 ]] && grep -q "bad.h5" "$W/err"
rc=0; "$G" moduli "$F" --strain -1 2>"$W/err" || rc=$?
[[ $rc == 2 ]] && grep -q "strain" "$W/err"
echo "moduli CLI: ok"
