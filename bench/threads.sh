#!/usr/bin/env bash
# Two threads against one on the peer benchmark (`granpack bench iso-compress`, n = 4000, the
# timed dense phase): runs 1 and 2 threads alternately, RUNS pairs, and prints each pair with the
# cache-line round trip between two threads measured just before it (bench_omp_region
# --round-trip-only): on a virtual machine the host may place the two virtual CPUs close together
# or far apart, and the two-thread speed follows (docs/PERFORMANCE.md). Prints the median ratio.
#
# Usage: bench/threads.sh [GRANPACK_BINARY] [RUNS] [BENCH_OMP_REGION_BINARY]
#   defaults: build/granpack, 3 pairs, the bench_omp_region next to the binary's build.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
gp="${1:-$here/../build/granpack}"
runs="${2:-3}"
rt_bin="${3:-$(dirname "$gp")/bench/bench_omp_region}"
[[ -x "$gp" ]] || { echo "threads.sh: granpack binary '$gp' not found or not executable" >&2; exit 2; }
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || { echo "threads.sh: RUNS must be a positive integer, got '$runs'" >&2; exit 2; }
rate() { OMP_NUM_THREADS="$1" "$gp" bench iso-compress --threads "$1" | awk '/^atom-steps\/s:/ {print $2}'; }
rtrip() { if [[ -x "$rt_bin" ]]; then "$rt_bin" 2 --round-trip-only | awk '{print $(NF - 1)}'; else echo "?"; fi; }
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : 0.5 * (a[NR / 2] + a[NR / 2 + 1])}'; }

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); load: $(cut -d' ' -f1-3 /proc/loadavg)"
ratios=()
for ((r = 1; r <= runs; ++r)); do
    rt=$(rtrip)
    one=$(rate 1)
    two=$(rate 2)
    ratio=$(awk -v a="$one" -v b="$two" 'BEGIN {printf "%.3f", b / a}')
    ratios+=("$ratio")
    echo "pair $r: round trip $rt ns, 1 thread $one, 2 threads $two atom-steps/s, ratio $ratio (load $(cut -d' ' -f1 /proc/loadavg))"
done
echo "median ratio 2 threads / 1 thread: $(printf '%s\n' "${ratios[@]}" | median) ($runs pairs)"
