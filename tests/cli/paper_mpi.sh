#!/usr/bin/env bash
# End-to-end under MPI: `granpack paper` on 3 ranks (rank 0 schedules and prepares too) makes
# the 2 samples of A at n = 108 (the smallest n the analysis accepts), gathers both analyses on
# rank 0 and writes results.json, well under a minute. A second run adds C (made from A of the
# same sample index): the A samples are reused and each C starts once its A is done.
# Usage: paper_mpi.sh GRANPACK MPIEXEC
set -euo pipefail
gp="$1"
mpiexec="$2"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
start=$(date +%s)
"$mpiexec" --allow-run-as-root --oversubscribe -np 3 \
  "$gp" paper --n 108 --samples 2 --states A --out "$out" 2> "$out/log"
took=$(( $(date +%s) - start ))
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
r = json.load(open(os.path.join(out, "results.json")))
assert r["n"] == 108, r["n"]
assert r["states"]["A"]["phi"]["samples"] == 2, r["states"]["A"]["phi"]
assert 0.58 < r["states"]["A"]["phi"]["mean"] < 0.68, r["states"]["A"]["phi"]
for k in (1, 2):
    assert os.path.exists(os.path.join(out, "A", f"s{k}.json")), k
log = open(os.path.join(out, "log")).read()
assert "3 MPI ranks" in log, log
assert log.count(" runs A s") == 2, log
assert log.count("A s1 done on rank") == 1 and log.count("A s2 done on rank") == 1, log
assert os.path.exists(os.path.join(out, "report.md"))
PY
grep "runs\|done on rank" "$out/log"
echo "3 ranks took ${took} s"
if (( took > 50 )); then echo "too slow: ${took} s"; exit 1; fi

"$mpiexec" --allow-run-as-root --oversubscribe -np 3 \
  "$gp" paper --n 108 --samples 2 --states A,C --no-rigidity --no-report --out "$out" \
  2> "$out/log2"
grep -q "preparing again" "$out/log2" && { echo "finished samples were not reused"; exit 1; }
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
r = json.load(open(os.path.join(out, "results.json")))
assert r["states"]["A"]["phi"]["samples"] == 2 and r["states"]["C"]["phi"]["samples"] == 2, r
assert r["states"]["C"]["x0"]["mean"] > 0.0, r["states"]["C"]["x0"]
log = open(os.path.join(out, "log2")).read().splitlines()
for k in (1, 2):
    a_done = next(i for i, l in enumerate(log) if f"A s{k} done on rank" in l)
    c_runs = next(i for i, l in enumerate(log) if f"runs C s{k}" in l)
    assert a_done < c_runs, (k, log)
PY
echo "second run (A reused, C from A) took $(( $(date +%s) - start - took )) s"
