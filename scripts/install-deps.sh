#!/usr/bin/env bash
# Installs the Debian 12 packages GraFT server builds against, when any is missing.
# With --container: only what scripts/container-test.sh runs the image with
# (a Docker engine, compose 1.29 and debootstrap for a local base image), and
# only the commands missing: an engine or compose from elsewhere is kept.
set -euo pipefail

if [[ "${1:-}" == --container ]]; then
  packages=()
  command -v dockerd >/dev/null 2>&1 || packages+=(docker.io)
  docker compose version >/dev/null 2>&1 || command -v docker-compose >/dev/null 2>&1 || packages+=(docker-compose)
  command -v debootstrap >/dev/null 2>&1 || packages+=(debootstrap)
  GRAFT_WITH_DEV_TOOLS=0
else
  packages=(build-essential cmake pkg-config libeigen3-dev libopencv-dev libcpp-httplib-dev
              nlohmann-json3-dev libcurl4-openssl-dev libssl-dev libgtest-dev libgmock-dev libbenchmark-dev
              libhiredis-dev)
fi
# npm lints the OpenAPI file in the test run; wrk drives the HTTP load benchmark;
# python3 runs scripts/record-responses.py (its determinism test); python3-yaml
# reads the compose and Kubernetes files in tests/deploy;
# python3-pip and python3-venv install the Python client offline in its tests (a venv, --user);
# chromium loads the inspector page in tests/server/inspector_test;
# clang with its runtimes (libFuzzer, ASan, UBSan: libclang-rt-14-dev) and
# llvm-symbolizer (llvm-14) build and run the fuzz targets (scripts/fuzz.sh);
# prometheus brings promtool, which checks the /metrics text in the tests;
# redis-server is the shared scene store the multi-replica tests start (live.store redis).
[[ "${GRAFT_WITH_DEV_TOOLS:-1}" == 1 ]] && packages+=(nodejs npm wrk clang libclang-rt-14-dev llvm-14 python3 python3-yaml prometheus
                                                  python3-pip python3-venv chromium redis-server)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# A machine whose node/npm came from elsewhere does not need Debian's.
if command -v npm >/dev/null 2>&1; then
  filtered=()
  for p in "${missing[@]}"; do [[ "$p" == nodejs || "$p" == npm ]] || filtered+=("$p"); done
  missing=("${filtered[@]}")
fi
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "installing: ${missing[*]}"
sudo_cmd=()
[[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
