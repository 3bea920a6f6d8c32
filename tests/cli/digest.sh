#!/usr/bin/env bash
# Bit-for-bit regression guard of the shipped recipes: prepares A, D and C (from that A) at
# n = 500, seed 1, and compares a SHA-256 of each packing's physical state (cell, positions,
# velocities, angular velocities, contact histories) with the digests recorded in
# digests.txt. The digests belong to one build configuration (Debian 12, g++ 12, -O3, generic
# x86-64, no GRANPACK_NATIVE): a change of compiler, flags or floating-point order changes
# them. A change that alters results on purpose must say so, show the statistics unchanged, and
# record the new digests (GRANPACK_RECORD_DIGESTS=1 prints them in the file's format).
# Usage: digest.sh GRANPACK_BINARY
set -euo pipefail
bin="$1"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$bin" prepare A --n 500 --seed 1 --quiet --out "$work/A.h5" >/dev/null
"$bin" prepare D --n 500 --seed 1 --quiet --out "$work/D.h5" >/dev/null
"$bin" prepare C --from "$work/A.h5" --n 500 --seed 1 --quiet --out "$work/C.h5" >/dev/null
/usr/bin/python3 - "$work" "$here/digests.txt" <<'PY'
import hashlib, os, sys
import h5py, numpy as np
work, table = sys.argv[1], sys.argv[2]
fields = ["cell/L", "cell/Ldot", "particles/position", "particles/velocity",
          "particles/angular_velocity", "particles/radius", "contacts/pairs",
          "contacts/normal_force", "contacts/deflection", "contacts/tangential_force",
          "contacts/normal"]
def digest(path):
    h = hashlib.sha256()
    with h5py.File(path, "r") as f:
        for name in fields:
            a = np.ascontiguousarray(f[name][()])
            h.update(name.encode()); h.update(str(a.shape).encode()); h.update(a.tobytes())
        h.update(str(int(f.attrs["steps"])).encode())
    return h.hexdigest()
got = {s: digest(os.path.join(work, s + ".h5")) for s in ["A", "D", "C"]}
if os.environ.get("GRANPACK_RECORD_DIGESTS"):
    for s, d in got.items():
        print(f"{s} {d}")
    sys.exit(0)
want = {}
for line in open(table):
    line = line.strip()
    if line and not line.startswith("#"):
        s, d = line.split()
        want[s] = d
bad = [s for s in got if got[s] != want.get(s)]
for s in got:
    print(f"{s}: {'same bits' if s not in bad else 'CHANGED'} ({got[s][:16]})")
sys.exit(1 if bad else 0)
PY
