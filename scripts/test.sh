#!/usr/bin/env bash
# One command for all tests: installs what is missing, builds, installs the
# pinned OpenAPI linter, and runs every test with ctest, the fuzzers and the
# container test. Under CI=true a missing shared data folder
# (GRAFT_SHARED_DIR), linter, engine or kubectl fails the run;
# elsewhere those tests skip with a message, and the last line counts skips.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
if command -v npm >/dev/null 2>&1 && [[ -f openapi/package-lock.json ]]; then
  npm ci --prefix openapi --no-audit --no-fund --loglevel=error
fi
ctest_log="$(mktemp)"
trap 'rm -f "$ctest_log"' EXIT
ctest_status=0
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 300 | tee "$ctest_log" || ctest_status=$?
skipped="$(sed -n 's/^[[:space:]]*[0-9]* - \(.*\) (Skipped)$/\1/p' "$ctest_log")"
if [[ -n "$skipped" ]]; then
  echo "skipped: $(wc -l <<<"$skipped") test(s): $(paste -sd ' ' <<<"$skipped")"
else
  echo "skipped: none"
fi
if ((ctest_status != 0)); then exit "$ctest_status"; fi
scripts/fuzz.sh 20  # then every libFuzzer target for 20 s on its corpus (clang build in build-fuzz/)
scripts/container-test.sh  # then the image, the compose stack and the Kubernetes manifests, run
