#!/usr/bin/env bash
# Two threads against one on the peer benchmark (`granpack bench iso-compress`, n = 4000, the
# timed dense phase): runs 1 and 2 threads alternately, RUNS pairs, and prints each pair with the
# cache-line round trip between two threads (bench_omp_region --round-trip-only) measured before,
# between and after its two runs: on a virtual machine the host may place the two virtual CPUs
# close together or far apart, and move them while a run lasts; the two-thread speed follows
# (docs/PERFORMANCE.md). Prints the median ratio, and the medians of the pairs whose two-thread
# run began and ended at a close placement (both round trips below CLOSE_NS, 200 by default) and
# of those at a far one (both at or above it).
#
# Usage: [CLOSE_NS=200] bench/threads.sh [GRANPACK_BINARY] [RUNS] [BENCH_OMP_REGION_BINARY]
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

close_ns="${CLOSE_NS:-200}"
[[ "$close_ns" =~ ^[1-9][0-9]*$ ]] || { echo "threads.sh: CLOSE_NS must be a positive integer, got '$close_ns'" >&2; exit 2; }
placement() { # close, far or mixed from two round trips (? when unmeasured)
    awk -v a="$1" -v b="$2" -v c="$close_ns" 'BEGIN {
        if (a == "?" || b == "?") print "?"; else if (a < c && b < c) print "close";
        else if (a >= c && b >= c) print "far"; else print "mixed" }'
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); load: $(cut -d' ' -f1-3 /proc/loadavg)"
ratios=() close=() far=()
for ((r = 1; r <= runs; ++r)); do
    rt0=$(rtrip)
    one=$(rate 1)
    rt1=$(rtrip)
    two=$(rate 2)
    rt2=$(rtrip)
    ratio=$(awk -v a="$one" -v b="$two" 'BEGIN {printf "%.3f", b / a}')
    where=$(placement "$rt1" "$rt2")
    ratios+=("$ratio")
    [[ "$where" == close ]] && close+=("$ratio")
    [[ "$where" == far ]] && far+=("$ratio")
    echo "pair $r: round trips $rt0 / $rt1 / $rt2 ns ($where), 1 thread $one, 2 threads $two atom-steps/s, ratio $ratio (load $(cut -d' ' -f1 /proc/loadavg))"
done
echo "median ratio 2 threads / 1 thread: $(printf '%s\n' "${ratios[@]}" | median) ($runs pairs)"
for where in close far; do
    declare -n set="$where"
    if ((${#set[@]} > 0)); then
        echo "median at the $where placement: $(printf '%s\n' "${set[@]}" | median) (${#set[@]} pairs)"
    else
        echo "median at the $where placement: no pair"
    fi
done
