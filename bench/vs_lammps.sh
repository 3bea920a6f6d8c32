#!/usr/bin/env bash
# Peer comparison: granpack's soft-sphere engine against LAMMPS on the same system
# (bench/lammps_iso_compress.in, or the file LAMMPS_INPUT names: 4000 frictional Hertz-Mindlin
# spheres compressed from a gas at Phi = 0.45, then a timed dense phase). Runs the two
# alternately, RUNS times each, so that a load change on a shared machine hits both; prints
# every atom-steps/s and the median ratio granpack / LAMMPS. bench/vs_peers.sh adds LIGGGHTS
# and YADE.
#
# Usage: bench/vs_lammps.sh [GRANPACK_BINARY] [THREADS] [RUNS] [STEPS]
#   defaults: build/granpack, 1 thread, 3 runs, 20000 timed steps (40000 warm-up steps).
# LAMMPS runs on one MPI rank with OMP_NUM_THREADS=THREADS (its GRANULAR pair style has no
# OpenMP variant in Debian's build, so it stays serial).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
gp="${1:-$here/../build/granpack}"
threads="${2:-1}"
runs="${3:-3}"
steps="${4:-20000}"
warm=40000
n=4000
input="${LAMMPS_INPUT:-$here/lammps_iso_compress.in}"
lmp="${LMP:-lmp}"
[[ -x "$gp" ]] || { echo "vs_lammps.sh: granpack binary '$gp' not found or not executable" >&2; exit 2; }
[[ -r "$input" ]] || { echo "vs_lammps.sh: LAMMPS input '$input' not readable" >&2; exit 2; }
command -v "$lmp" >/dev/null || { echo "vs_lammps.sh: '$lmp' not found (Debian package lammps)" >&2; exit 2; }

median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : 0.5 * (a[NR / 2] + a[NR / 2 + 1])}'; }

gp_rates=() lmp_rates=()
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); load: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((r = 1; r <= runs; ++r)); do
    g=$(OMP_NUM_THREADS="$threads" "$gp" bench iso-compress --n "$n" --warm "$warm" --steps "$steps" \
        --threads "$threads" | awk '/^atom-steps\/s:/ {print $2}')
    # LAMMPS prints one "Performance:" line per run command; the second is the timed phase.
    t=$(OMP_NUM_THREADS="$threads" "$lmp" -in "$input" -var NSTEP "$steps" -var WARM "$warm" -log none |
        awk '/^Performance:/ {k++; if (k == 2) for (i = 1; i <= NF; ++i) if ($(i + 1) ~ /^timesteps\/s/) print $i}')
    l=$(awk -v t="$t" -v n="$n" 'BEGIN {printf "%.4g", t * n}')
    gp_rates+=("$g")
    lmp_rates+=("$l")
    echo "run $r: granpack $g atom-steps/s, LAMMPS $l atom-steps/s (load $(cut -d' ' -f1 /proc/loadavg))"
done
gm=$(printf '%s\n' "${gp_rates[@]}" | median)
lm=$(printf '%s\n' "${lmp_rates[@]}" | median)
echo "median: granpack $gm, LAMMPS $lm atom-steps/s (threads $threads, $runs runs)"
awk -v g="$gm" -v l="$lm" 'BEGIN {printf "ratio granpack/LAMMPS (median): %.2f\n", g / l}'
