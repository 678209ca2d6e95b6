#!/bin/bash
# SPDX-License-Identifier: MIT
# Builds every libFuzzer target with clang in its own build folder and runs each for SECONDS
# (default 60) from its seed corpus; exits 1 on any finding (crash, sanitizer report, leak,
# timeout, out-of-memory). Usage: bash tests/fuzz/run.sh [SECONDS] [TARGET...]
# RKG_FUZZ_BUILD_DIR (default build-fuzz) is the build folder; findings go to its artifacts/.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
seconds="${1:-60}"
shift || true
build="${RKG_FUZZ_BUILD_DIR:-$root/build-fuzz}"
bash "$root/deploy/install-deps.sh"
jobs="${RKG_JOBS:-$(nproc)}"

start=$(date +%s)
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DRKG_FUZZ=ON -DRKG_BUILD_TESTS=ON -DRKG_WERROR=OFF >/dev/null
cmake --build "$build" -j"$jobs" --target rkg_fuzz
echo "fuzz build: $(( $(date +%s) - start )) s"

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for src in "$root"/tests/fuzz/*_fuzz.cpp; do
    [ -e "$src" ] && targets+=("$(basename "$src" _fuzz.cpp)")
  done
fi
if [ ${#targets[@]} -eq 0 ]; then
  echo "no fuzz targets in tests/fuzz (nothing run)"
  exit 0
fi

mkdir -p "$build/artifacts"
failed=()
summary=()
for t in "${targets[@]}"; do
  bin=$(find "$build/tests/fuzz" -maxdepth 1 -type f -name "rkg_${t}_fuzz" | head -n 1)
  [ -n "$bin" ] || { echo "rkg_${t}_fuzz was not built" >&2; failed+=("$t"); continue; }
  # New inputs go to the build's corpus; the repository's seeds are read, never written.
  work="$build/corpus/$t"
  seeds="$root/tests/fuzz/corpus/$t"
  mkdir -p "$work" "$seeds"
  dict=()
  [ -f "$root/tests/fuzz/$t.dict" ] && dict=(-dict="$root/tests/fuzz/$t.dict")
  log="$build/artifacts/$t.log"
  echo "== $t: ${seconds} s"
  rc=0
  "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" "${dict[@]}" \
    "$work" "$seeds" > "$log" 2>&1 || rc=$?
  execs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log" | tail -n 1)
  line="$t: ${execs:-?} runs, corpus $(find "$work" -type f | wc -l) files, exit $rc"
  summary+=("$line")
  if [ "$rc" -ne 0 ]; then
    failed+=("$t")
    grep -E "ERROR: |SUMMARY: |Test unit written to|runtime error" "$log" | head -n 20 >&2 || true
    echo "full log: $log" >&2
  fi
done

echo "fuzzing, ${seconds} s per target:"
printf '  %s\n' "${summary[@]}"
if [ ${#failed[@]} -ne 0 ]; then
  echo "findings in: ${failed[*]} (inputs in $build/artifacts)" >&2
  exit 1
fi
echo "no findings"
