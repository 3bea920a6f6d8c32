#!/usr/bin/env bash
# Peer comparison side by side: granpack's soft-sphere engine against LAMMPS, LIGGGHTS and YADE
# on the benchmark system (bench/lammps_iso_compress.in; bench/liggghts_iso_compress.in and
# bench/yade_iso_compress.py say at their top how their systems differ). Each round runs granpack
# and then every installed peer, RUNS rounds, so that a load change on a shared machine hits all
# of them; prints every atom-steps/s of the timed dense phase (warm-up excluded) with the load of
# that minute, and the median ratio granpack / peer. The fixed-cell peers (LIGGGHTS; YADE by
# default) are compressed to the solid fraction granpack reached in the same round.
#
# Usage: bench/vs_peers.sh [GRANPACK_BINARY] [THREADS] [RUNS] [STEPS]
#   defaults: build/granpack, 1 thread, 3 runs, 20000 timed steps after WARM (40000) warm-up
#   steps, for every code (YADE_WARM, YADE_STEPS may shorten YADE's).
# PEERS selects peers (default "lammps liggghts yade"); LMP, LIGGGHTS, YADE name the binaries,
# LAMMPS_INPUT another LAMMPS input.
# A peer that is not installed is skipped with a message (Debian packages lammps, liggghts,
# yade). Every peer runs serially: one MPI rank, OMP_NUM_THREADS=THREADS (YADE -j THREADS).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
gp="${1:-$here/../build/granpack}"
threads="${2:-1}"
runs="${3:-3}"
steps="${4:-20000}"
warm="${WARM:-40000}"
n=4000
yade_warm="${YADE_WARM:-$warm}"
yade_steps="${YADE_STEPS:-$steps}"
lmp="${LMP:-lmp}"
lammps_input="${LAMMPS_INPUT:-$here/lammps_iso_compress.in}"
liggghts="${LIGGGHTS:-liggghts}"
yade="${YADE:-yade}"
[[ -x "$gp" ]] || { echo "vs_peers.sh: granpack binary '$gp' not found or not executable" >&2; exit 2; }

peers=()
for p in ${PEERS:-lammps liggghts yade}; do
    case "$p" in
    lammps)
        bin="$lmp"
        [[ -r "$lammps_input" ]] || { echo "vs_peers.sh: LAMMPS input '$lammps_input' not readable" >&2; exit 2; }
        ;;
    liggghts) bin="$liggghts" ;;
    yade) bin="$yade" ;;
    *) echo "vs_peers.sh: unknown peer '$p' (lammps, liggghts, yade)" >&2; exit 2 ;;
    esac
    if command -v "$bin" >/dev/null; then
        peers+=("$p")
    else
        echo "vs_peers.sh: skipping $p: '$bin' not found (Debian package $p)"
    fi
done

median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : 0.5 * (a[NR / 2] + a[NR / 2 + 1])}'; }
load() { cut -d' ' -f1 /proc/loadavg; }

# One timed run of a peer; prints its atom-steps/s (empty if the run failed).
run_peer() {
    local p="$1" phi="$2"
    case "$p" in
    lammps) # one "Performance:" line per run command; the second is the timed phase
        OMP_NUM_THREADS="$threads" "$lmp" -in "$lammps_input" -var NSTEP "$steps" \
            -var WARM "$warm" -log none |
            awk -v n="$n" '/^Performance:/ {k++; if (k == 2) for (i = 1; i <= NF; ++i)
                if ($(i + 1) ~ /^timesteps\/s/) printf "%.4g\n", $i * n}' ;;
    liggghts) # "Loop time of T on 1 procs for N steps with n atoms"; the second is the timed phase
        OMP_NUM_THREADS="$threads" "$liggghts" -in "$here/liggghts_iso_compress.in" \
            -var NSTEP "$steps" -var WARM "$warm" -var PHI "$phi" -log none |
            awk '/^Loop time of/ {k++; if (k == 2) printf "%.4g\n", $9 * $12 / $4}' ;;
    yade)
        OMP_NUM_THREADS="$threads" NSTEP="$yade_steps" WARM="$yade_warm" PHI="$phi" \
            "$yade" -n -x -j"$threads" "$here/yade_iso_compress.py" 2>/dev/null |
            awk '/^atom-steps\/s:/ {print $2}' ;;
    esac
}

declare -A rates
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "peers: ${peers[*]:-none}; threads $threads, $runs runs"
for ((r = 1; r <= runs; ++r)); do
    out=$(OMP_NUM_THREADS="$threads" "$gp" bench iso-compress --n "$n" --warm "$warm" --steps "$steps" \
        --threads "$threads")
    g=$(awk '/^atom-steps\/s:/ {print $2}' <<<"$out")
    phi=$(awk '/^phi:/ {print $2}' <<<"$out")
    rates[granpack]+="$g "
    echo "run $r: granpack $g atom-steps/s (Phi $phi, load $(load))"
    for p in "${peers[@]}"; do
        v=$(run_peer "$p" "$phi")
        [[ -n "$v" ]] || { echo "vs_peers.sh: $p run failed" >&2; exit 1; }
        rates[$p]+="$v "
        echo "run $r: $p $v atom-steps/s (load $(load))"
    done
done
gm=$(printf '%s\n' ${rates[granpack]} | median)
echo "median: granpack $gm atom-steps/s"
for p in "${peers[@]}"; do
    pm=$(printf '%s\n' ${rates[$p]} | median)
    awk -v p="$p" -v g="$gm" -v m="$pm" 'BEGIN {printf "median: %s %s atom-steps/s; ratio granpack/%s (median): %.2f\n", p, m, p, g / m}'
done
echo "load at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
