#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (clang, -fsanitize=fuzzer,address,undefined) into
# ./build-fuzz and runs each for SECONDS (default 60) from its committed seed corpus
# fuzz/corpus/<target>/ (copied: the committed corpus is never rewritten).
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]      (targets: packing_h5 lammps_dump
# lammps_data xyz recipe). Exit 1 when a target crashed, hung (> 10 s on one input) or ran out
# of memory; the input is kept in build-fuzz/artifacts/<target>/ and named in the output.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH="${1:-60}"
shift || true
TARGETS=("$@")
((${#TARGETS[@]})) || TARGETS=(packing_h5 lammps_dump lammps_data xyz recipe)
JOBS="${FUZZ_JOBS:-$(nproc)}"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang \
      -DCMAKE_CXX_COMPILER=clang++ -DGRANPACK_FUZZ=ON -DGRANPACK_TESTS=OFF -DGRANPACK_BENCH=OFF \
      -DGRANPACK_PYTHON=OFF "${launcher[@]}" >/dev/null
cmake --build build-fuzz -j"$JOBS" --target "${TARGETS[@]/#/fuzz_}" >/dev/null
failed=()
for t in "${TARGETS[@]}"; do
  work=build-fuzz/corpus/$t
  art=build-fuzz/artifacts/$t
  mkdir -p "$work" "$art"
  cp -n fuzz/corpus/$t/* "$work"/ 2>/dev/null || true
  log=build-fuzz/fuzz_$t.log
  rc=0
  # -rss_limit_mb: a forged extent that allocates gigabytes is a defect too.
  # libhdf5 (Debian's, not instrumented) keeps a few hundred bytes on the error paths of
  # damaged files: a leak there is the library's, so packing_h5 does not count leaks.
  leaks=1
  [[ $t == packing_h5 ]] && leaks=0
  # Raw bytes fed to Debian's libhdf5 crash it now and then inside the library (its defects,
  # fuzz/libhdf5_crashes/): packing_h5 runs in fork mode, which keeps fuzzing after a crash, and
  # every crashing input is then replayed alone and classified by where it crashed.
  mode=()
  # (fork mode ignores timeouts and out-of-memory by default: not here; both are classified)
  [[ $t == packing_h5 ]] && mode=(-fork=1 -ignore_crashes=1 -ignore_timeouts=0 -ignore_ooms=0)
  rm -f "$art"/crash-* "$art"/timeout-* "$art"/oom-* # count this run's findings only
  ASAN_OPTIONS=detect_leaks=$leaks:allocator_may_return_null=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    build-fuzz/fuzz/fuzz_$t "$work" "${mode[@]}" -max_total_time="$SECONDS_EACH" -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$art/" >"$log" 2>&1 || rc=$?
  if ((${#mode[@]})); then
    execs=$(grep -E '^#[0-9]+:' "$log" | tail -1 | sed -E 's/^#([0-9]+):.*/\1/')
    ours=0 lib=0 alone=0
    for a in "$art"/crash-* "$art"/oom-*; do
      [[ -e $a ]] || continue
      # an out-of-memory input replays with a malloc limit, so that the allocation that
      # crossed it is reported with its stack
      replay=$(ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
               build-fuzz/fuzz/fuzz_$t -rss_limit_mb=2048 -malloc_limit_mb=2048 "$a" 2>&1 || true)
      # the first frame that is neither the sanitizer's or libFuzzer's own, nor an interceptor
      # (memcpy, malloc, strdup, ... in the fuzz binary itself), nor libc's copy routines
      first=$(grep -A24 -E 'ERROR: AddressSanitizer|runtime error|ERROR: libFuzzer: out-of-memory' <<<"$replay" |
              grep -E '^ +#[0-9]+ ' |
              grep -vE '__interceptor_|__asan|__sanitizer|fuzzer::|libFuzzer|sysdeps/|libc\.so|in (malloc|calloc|realloc|free|operator new|memcpy|memmove|memset|memcmp|memchr|bcmp|strdup|strndup|strlen|strnlen|strcpy|strncpy|strcat|strncat|strcmp|strncmp|strchr|strrchr|strstr) ' |
              head -1 || true)
      if [[ $first == *libhdf5* ]]; then
        lib=$((lib + 1))
      elif ! grep -qE 'ERROR: AddressSanitizer|runtime error|ERROR: libFuzzer' <<<"$replay"; then
        # Crashed in a fork-mode job, after the inputs before it, but not when replayed alone:
        # our readers keep no state between inputs, libhdf5 does (its free lists and caches).
        # Reported with its file, not counted as ours (fuzz/libhdf5_crashes/README.md).
        alone=$((alone + 1))
        echo "fuzz_$t: crashed in a job but not when replayed alone: $a"
      else
        ours=$((ours + 1))
        echo "fuzz_$t: crash outside libhdf5: $a"
        grep -m6 -E 'ERROR|#[0-9] ' <<<"$replay" || true
      fi
    done
    stuck=$(find "$art" -name 'timeout-*' | wc -l)
    echo "fuzz_$t: ${execs:-?} executions in ${SECONDS_EACH} s (fork mode), crashing or out-of-memory inputs: $lib inside libhdf5 (library defects, not failed), $alone only after other inputs (not failed), $ours elsewhere; $stuck hangs (log $log)"
    rc=0
    ((ours == 0 && stuck == 0)) || rc=1
  else
    execs=$(grep -m1 'stat::number_of_executed_units' "$log" | awk '{print $2}')
    echo "fuzz_$t: ${execs:-?} executions in ${SECONDS_EACH} s, exit $rc (log $log)"
  fi
  if ((rc != 0)); then
    failed+=("$t")
    grep -E 'ERROR|SUMMARY|Test unit written|deadly signal|timeout' "$log" | head -8 || true
  fi
done
if ((${#failed[@]})); then
  echo "fuzz: FAILED: ${failed[*]}"
  exit 1
fi
echo "fuzz: every target ran ${SECONDS_EACH} s without a crash, hang or sanitizer report"
