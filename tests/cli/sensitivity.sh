#!/usr/bin/env bash
# End-to-end: `granpack sensitivity D --n 108 --samples 2 --vary mu=0 --vary zeta=0.5` writes
# sensitivity.json and SENSITIVITY.md; the mu = 0 row is frictionless physics (z* >= 6 on the
# backbone, no divalent spheres, no mobilised friction, denser than the mu = 0.3 baseline on
# the same seeds); a second run reuses every sample. Then a stage field: C with
# --vary mix.collisions=0 runs its mix stage with 0 collisions and closes A's contacts again.
set -euo pipefail
gp="$1"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$gp" sensitivity D --n 108 --samples 2 --vary mu=0 --vary zeta=0.5 --jobs 2 --out "$out" \
  2> "$out/log"
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
j = json.load(open(os.path.join(out, "sensitivity.json")))
assert j["recipe"] == "D" and j["n"] == 108 and j["samples"] == 2, j
assert j["baseline_values"] == {"mu": 0.3, "zeta": 0.98}, j["baseline_values"]
rows = {r["name"]: r for r in j["rows"]}
assert set(rows) == {"D", "D@mu=0", "D@zeta=0.5"}, rows.keys()
base, fl = rows["D"]["quantities"], rows["D@mu=0"]
for q in ("phi", "z_star", "x0", "x2", "Z2", "M1", "M2"):
    assert base[q]["samples"] == 2, (q, base[q])
    assert fl["paired_difference"][q]["samples"] == 2, q
q = fl["quantities"]
assert q["z_star"]["mean"] >= 6.0 - 1e-9, q["z_star"]
assert q["x2"]["mean"] == 0.0 and q["M1"]["mean"] == 0.0 and q["M2"]["mean"] == 0.0, q
assert 4.2 < base["z_star"]["mean"] < 4.9 and base["M1"]["mean"] > 0.05, base
d = fl["paired_difference"]["phi"]
assert d["mean"] > 0.02, d  # frictionless spheres pack denser than mu = 0.3 ones
md = open(os.path.join(out, "SENSITIVITY.md")).read()
assert "## mu (baseline 0.3)" in md and "## zeta (baseline 0.98)" in md, md
for r in ("D@mu=0", "D@zeta=0.5"):
    assert os.path.exists(os.path.join(out, r, "s2.h5")), r
print(f"D: z* {base['z_star']['mean']:.3f}; mu = 0: z* {q['z_star']['mean']:.3f}, dPhi {d['mean']:+.4f} +- {d['standard_error']:.4f}")
PY
"$gp" sensitivity D --n 108 --samples 2 --vary mu=0 --vary zeta=0.5 --out "$out" 2> "$out/log2"
grep -q "preparing again" "$out/log2" && { echo "finished samples were not reused"; exit 1; }
grep -q "equilibrate" "$out/log2" && { echo "a sample was prepared again"; exit 1; }
echo "second run reused every sample"

# A stage field (`--vary KIND.FIELD`): C without the event-driven mixing (mix.collisions = 0).
# The row's packings are made with the field changed (the mix stage's record says 0 collisions),
# its A is the baseline's, and the physics shows: without mixing the dilated A closes its own
# contacts again, so z* rises well above the mixed C's (+0.36 +- 0.01 at n = 1372).
out2="$out/stage"
"$gp" sensitivity C --n 108 --samples 2 --vary mix.collisions=0 --jobs 2 --out "$out2" \
  2> "$out/log3"
grep -q "C@mix.collisions=0 s1: mix collisions=0 " "$out/log3" ||
  { echo "the varied row's mix stage did not run with 0 collisions"; exit 1; }
grep -q "^C s1: mix collisions=50 " "$out/log3" ||
  { echo "the baseline's mix stage did not run with 50 collisions"; exit 1; }
/usr/bin/python3 - "$out2" <<'PY'
import json, os, sys
out = sys.argv[1]
j = json.load(open(os.path.join(out, "sensitivity.json")))
assert j["baseline_values"] == {"mix.collisions": 50}, j["baseline_values"]
rows = {r["name"]: r for r in j["rows"]}
assert set(rows) == {"C", "C@mix.collisions=0"}, rows.keys()
d = rows["C@mix.collisions=0"]["paired_difference"]["z_star"]
assert d["samples"] == 2 and d["mean"] > 0.1, d
md = open(os.path.join(out, "SENSITIVITY.md")).read()
assert "## mix.collisions (baseline 50)" in md, md
print(f"C without mixing: z* {d['mean']:+.3f} +- {d['standard_error']:.3f} from the mixed C")
PY
