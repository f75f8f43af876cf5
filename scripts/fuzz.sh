#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz; clang with ASan and UBSan) into
# build-fuzz/ and runs each for SECONDS on its seed corpus, one target per core at
# a time. Fails when any target crashes, hangs (an input over 30 s), leaks or
# gets a sanitizer report.
# New inputs are kept in build-fuzz/corpus/<target>/, failing inputs in
# build-fuzz/artifacts/<target>/ (replay one: build-fuzz/tests/fuzz/fuzz_<target> FILE).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:?usage: scripts/fuzz.sh SECONDS}"
build=build-fuzz

launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build" -DGRAFT_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=None "${launcher[@]}" >/dev/null
cmake --build "$build" -j "$(nproc)" --target graft_fuzzers

export UBSAN_OPTIONS=print_stacktrace=1

# Runs one target on its corpus; the verdict goes to $build/verdicts/<name>
# ("ok: ..." or "FAILED ..."), so targets can run side by side.
fuzz_one() {
  local target=$1 name seeds corpus artifacts log dict own status=0 runs speed coverage verdict
  name=$(basename "$target")
  name=${name#fuzz_}
  verdict=$build/verdicts/$name
  seeds=tests/fuzz/corpus/$name
  if [[ ! -d "$seeds" ]]; then
    echo "FAILED: no seed corpus ($seeds)" >"$verdict"
    return
  fi
  corpus=$build/corpus/$name
  artifacts=$build/artifacts/$name
  log=$build/logs/$name.log
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  # One dictionary per run: the JSON tokens plus the target's own, if any.
  dict=$build/dicts/$name.dict
  mkdir -p "$(dirname "$dict")"
  own=tests/fuzz/dict/$name.dict
  [[ "$name" == routes_* ]] && own=tests/fuzz/dict/routes.dict
  cat tests/fuzz/dict/json.dict > "$dict"
  [[ -f "$own" ]] && cat "$own" >> "$dict"

  "$target" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
    -dict="$dict" -artifact_prefix="$artifacts/" "$corpus" "$seeds" >"$log" 2>&1 || status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  coverage=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -1 || true)
  if [[ $status -ne 0 ]]; then
    { echo "FAILED (exit $status); log $log, input in $artifacts/"
      grep -E -m5 'ERROR|runtime error|check failed|terminate|Deadly|Timeout' "$log" || true; } >"$verdict"
  else
    echo "ok: ${runs:-?} runs, ${speed:-?} exec/s, $coverage" >"$verdict"
  fi
}

# One target per core at a time: each libFuzzer run is a single process.
rm -rf "$build/verdicts"
mkdir -p "$build/verdicts"
jobs_max=$(nproc)
names=()
for target in "$build"/tests/fuzz/fuzz_*; do
  [[ -x "$target" && -f "$target" ]] || continue
  while (( $(jobs -rp | wc -l) >= jobs_max )); do wait -n || true; done
  fuzz_one "$target" &
  name=$(basename "$target")
  names+=("${name#fuzz_}")
done
wait

failed=()
for name in "${names[@]}"; do
  verdict=$(cat "$build/verdicts/$name" 2>/dev/null || echo "FAILED: no verdict")
  echo "fuzz: $name $verdict"
  [[ "$verdict" == ok:* ]] || failed+=("$name")
done

if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz: failed: ${failed[*]}"
  exit 1
fi
