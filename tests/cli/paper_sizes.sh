#!/usr/bin/env bash
# End-to-end: `granpack paper --sizes` prepares the same states and samples at an extra n into
# DIR/n<N>/, writes them under `sizes` in results.json, and the report draws phi_vs_n.png and
# a table of Phi per n.
set -euo pipefail
gp="$1"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$gp" paper --n 108 --sizes 256 --samples 2 --states A --jobs 2 --no-rigidity --out "$out" \
  2> "$out/log"
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
r = json.load(open(os.path.join(out, "results.json")))
assert r["n"] == 108 and r["states"]["A"]["phi"]["samples"] == 2, r["states"]["A"]["phi"]
big = r["sizes"]["256"]
assert big["n"] == 256 and big["states"]["A"]["phi"]["samples"] == 2, big["states"]["A"]["phi"]
assert 0.6 < big["states"]["A"]["phi"]["mean"] < 0.66, big["states"]["A"]["phi"]
for k in (1, 2):
    assert os.path.exists(os.path.join(out, "n256", "A", f"s{k}.h5")), k
    assert os.path.exists(os.path.join(out, "A", f"s{k}.h5")), k
assert os.path.getsize(os.path.join(out, "phi_vs_n.png")) > 1000
rep = open(os.path.join(out, "report.md")).read()
assert "| state | n = 108 | n = 256 | n → ∞ |" in rep, rep
assert "phi_vs_n.png" in rep
PY
"$gp" paper --n 108 --sizes 256 --samples 2 --states A --no-rigidity --no-report --out "$out" \
  2> "$out/log2"
grep -q "preparing again" "$out/log2" && { echo "finished samples were not reused"; exit 1; }
echo ok
