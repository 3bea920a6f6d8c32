#!/usr/bin/env bash
# Time-step study: states A and D prepared at several dt_factor values and seeds; the
# final packings analysed (granpack analyze --json: Phi, z*, x0, x2, Z(2), M1, M2 and the
# MODEL.md section 4 equilibrium criteria) and each prepare's wall and CPU time recorded.
#
# Usage: bench/dt_study.sh GRANPACK_BINARY OUTDIR [--table]
#   environment: STATES ("A D"), FACTORS ("0.1 0.15 0.2 0.3"), SEEDS ("1 2 3"), N (1372),
#   NICE (19). --table: run nothing, print the table of what OUTDIR holds.
# Order: every A run first (shorter), then D with seeds 1-2 for all factors, then the remaining
# seeds. Resumable: a run whose OUTDIR/<state>_f<factor>_s<seed>.time (done) or .failed (prepare
# exited non-zero, e.g. the run blew up; or written by hand for a run stopped or not run: the reason
# is the file's content) exists is skipped; one
# that was interrupted resumes from granpack's checkpoint (its .time then says resumed=1 and the
# wall/CPU time cover the last attempt only). Two instances may run at once on the same OUTDIR:
# each run is claimed with a lock directory (a lock whose process is gone is taken over).
# Prints one row per run and, per (state, factor), mean +- standard error over the seeds
# (standard error = sample std (k - 1) / sqrt(k)), then the comparison with the reference factor
# (REF, 0.1): a factor gives "the same" state when every quantity Q (Phi, z*, x0, x2, Z(2), M1,
# M2) has |mean_f - mean_ref| <= SE_ref (the rule: within one standard error of the
# reference result) and every run of it met the equilibrium criteria; also printed, as a
# less strict check, d / sqrt(SE_f^2 + SE_ref^2) for each Q.
set -euo pipefail
gp="${1:?usage: dt_study.sh GRANPACK_BINARY OUTDIR [--table]}"
out="${2:?usage: dt_study.sh GRANPACK_BINARY OUTDIR [--table]}"
mode="${3:-run}"
states="${STATES:-A D}"
factors="${FACTORS:-0.1 0.15 0.2 0.3}"
seeds="${SEEDS:-1 2 3}"
n="${N:-1372}"
nice_level="${NICE:-19}"
[[ -x "$gp" ]] || { echo "dt_study.sh: granpack binary '$gp' not found or not executable" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "dt_study.sh: /usr/bin/time not found (Debian package time)" >&2; exit 2; }
mkdir -p "$out"

# The run list, in the order described above.
runs=()
for s in $states; do
    if [[ "$s" == A ]]; then
        for seed in $seeds; do for f in $factors; do runs+=("$s $f $seed"); done; done
    else
        for seed in $seeds; do
            [[ "$seed" == 1 || "$seed" == 2 ]] || continue
            for f in $factors; do runs+=("$s $f $seed"); done
        done
        for seed in $seeds; do
            [[ "$seed" == 1 || "$seed" == 2 ]] && continue
            for f in $factors; do runs+=("$s $f $seed"); done
        done
    fi
done

claim() { # claim LOCKDIR: 0 when this process now holds it
    if mkdir "$1" 2>/dev/null; then echo $$ >"$1/pid"; return 0; fi
    local pid
    pid=$(cat "$1/pid" 2>/dev/null || echo "")
    if [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null; then return 1; fi
    echo $$ >"$1/pid" # the holder is gone: take it over
    return 0
}

if [[ "$mode" != --table ]]; then
    for r in "${runs[@]}"; do
        read -r s f seed <<<"$r"
        stem="$out/${s}_f${f}_s${seed}"
        [[ -e "$stem.time" || -e "$stem.failed" ]] && continue
        claim "$stem.lock" || continue
        [[ -e "$stem.time" || -e "$stem.failed" ]] && { rm -rf "$stem.lock"; continue; }
        resumed=0
        [[ -e "$stem.h5.checkpoint.h5" || -e "$stem.checkpoint.h5" ]] && resumed=1
        echo "$(date -u +%H:%M:%S) start $s dt_factor $f seed $seed (load $(cut -d' ' -f1 /proc/loadavg))" >&2
        if OMP_NUM_THREADS=1 /usr/bin/time -f "%e %U %S" -o "$stem.rusage" \
            nice -n "$nice_level" "$gp" prepare "$s" --n "$n" --seed "$seed" --dt-factor "$f" \
            --threads 1 --quiet --out "$stem.h5" >"$stem.log" 2>&1; then
            nice -n "$nice_level" "$gp" analyze "$stem.h5" --json >"$stem.json.tmp"
            mv "$stem.json.tmp" "$stem.json"
            read -r wall user sys <"$stem.rusage"
            steps=$(awk '/^prepared / {for (i = 1; i <= NF; ++i) if ($(i + 1) == "MD") print $i}' "$stem.log")
            echo "wall=$wall cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN {print u + s}') steps=$steps resumed=$resumed load_end=$(cut -d' ' -f1 /proc/loadavg)" >"$stem.time.tmp"
            mv "$stem.time.tmp" "$stem.time"
            echo "$(date -u +%H:%M:%S) done  $s dt_factor $f seed $seed: $(cat "$stem.time")" >&2
        else
            grep -m1 '^granpack:' "$stem.log" >"$stem.failed" || echo "prepare failed, see $stem.log" >"$stem.failed"
            echo "$(date -u +%H:%M:%S) FAILED $s dt_factor $f seed $seed: $(cat "$stem.failed")" >&2
        fi
        rm -rf "$stem.lock"
    done
fi

# The table: python3 (standard library only) over the .json and .time files.
python3 - "$out" "$states" "$factors" "$seeds" "${REF:-0.1}" <<'EOF'
import json, math, os, sys
out, states, factors, seeds = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), sys.argv[4].split()
ref = sys.argv[5]
def get(j, path):
    for k in path.split("."):
        j = j[k]
    return float(j) if j is not None else float("nan")
# name, path in the analyze JSON (docs/ANALYSIS.md), format
Q = [("Phi", "phi", "{:.5f}"), ("z*", "z_star", "{:.4f}"), ("x0", "x0", "{:.4f}"),
     ("x2", "divalent.x2", "{:.4f}"), ("Z(2)", "forces.Z_2", "{:.4f}"),
     ("M1", "forces.M_1", "{:.4f}"), ("M2", "forces.M_2", "{:.4f}"),
     ("eq_force", "equilibrium.force.value", "{:.2e}"), ("eq_moment", "equilibrium.moment.value", "{:.2e}"),
     ("eq_stress", "equilibrium.stress.value", "{:.2e}"), ("eq_kinetic", "equilibrium.kinetic.value", "{:.2e}")]
T = [("steps", "{:.0f}"), ("wall_s", "{:.0f}"), ("cpu_s", "{:.0f}")]
rows = {}
print("per run:")
print("| state | dt_factor | seed | " + " | ".join(q[0] for q in Q) + " | all_met | MD steps | wall s | CPU s | resumed |")
print("|" + "---|" * (len(Q) + 8))
for s in states:
    for f in factors:
        for seed in seeds:
            stem = os.path.join(out, f"{s}_f{f}_s{seed}")
            if os.path.exists(stem + ".failed"):
                print(f"| {s} | {f} | {seed} | not completed: " + open(stem + ".failed").read().strip()[:200] + " |")
                continue
            if not (os.path.exists(stem + ".json") and os.path.exists(stem + ".time")):
                continue
            j = json.load(open(stem + ".json"))
            t = dict(kv.split("=") for kv in open(stem + ".time").read().split())
            v = {q[0]: get(j, q[1]) for q in Q}
            v["all_met"] = bool(j["equilibrium"]["all_met"])
            v["steps"], v["wall_s"], v["cpu_s"] = float(t["steps"] or "nan"), float(t["wall"]), float(t["cpu"])
            rows.setdefault((s, f), []).append(v)
            print(f"| {s} | {f} | {seed} | " + " | ".join(q[2].format(v[q[0]]) for q in Q)
                  + f" | {j['equilibrium']['all_met']} | {v['steps']:.0f} | {v['wall_s']:.0f} | {v['cpu_s']:.0f} | {t['resumed']} |")
def mse(xs):
    k = len(xs)
    m = sum(xs) / k
    se = math.sqrt(sum((x - m) ** 2 for x in xs) / (k - 1) / k) if k > 1 else float("nan")
    return m, se
print()
print("mean +- standard error over the seeds:")
print("| state | dt_factor | k | " + " | ".join(q[0] for q in Q) + " | " + " | ".join(t[0] for t in T) + " |")
print("|" + "---|" * (len(Q) + len(T) + 3))
for (s, f), vs in rows.items():
    cells = []
    for name, fmt in [(q[0], q[2]) for q in Q] + list(T):
        m, se = mse([v[name] for v in vs])
        cells.append(fmt.format(m) + " ± " + fmt.format(se))
    print(f"| {s} | {f} | {len(vs)} | " + " | ".join(cells) + " |")
print()
print(f"against dt_factor {ref}: d = mean_f - mean_ref per quantity, [d/SE_ref ; d/sqrt(SE_f^2 + SE_ref^2)]")
stat = Q[:7]
print("| state | dt_factor | k | " + " | ".join(q[0] for q in stat) + " | all met | same (rule) |")
print("|" + "---|" * (len(stat) + 5))
for s in states:
    if (s, ref) not in rows or len(rows[(s, ref)]) < 2:
        continue
    r0 = rows[(s, ref)]
    for f in factors:
        if f == ref:
            continue
        failed = [sd for sd in seeds if os.path.exists(os.path.join(out, f"{s}_f{f}_s{sd}.failed"))]
        if failed:
            print(f"| {s} | {f} | - | not completed (seeds {' '.join(failed)}) |" + " |" * (len(stat) - 1) + " - | no |")
            continue
        if (s, f) not in rows or len(rows[(s, f)]) < 2:
            continue
        vs = rows[(s, f)]
        cells, same = [], all(v["all_met"] for v in vs)
        for name, path, fmt in stat:
            m0, se0 = mse([v[name] for v in r0])
            m1, se1 = mse([v[name] for v in vs])
            d = m1 - m0
            within = abs(d) <= se0
            same = same and within
            a = d / se0 if se0 > 0 else (0.0 if d == 0 else float("inf"))
            c = math.hypot(se0, se1)
            b = d / c if c > 0 else (0.0 if d == 0 else float("inf"))
            cells.append(f"{'' if within else '**'}{a:+.1f}{'' if within else '**'} ; {b:+.1f}")
        print(f"| {s} | {f} | {len(vs)} | " + " | ".join(cells)
              + f" | {all(v['all_met'] for v in vs)} | {'yes' if same else 'no'} |")
EOF
