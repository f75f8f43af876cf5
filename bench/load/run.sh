#!/usr/bin/env bash
# HTTP load run: starts graft-server on loopback and drives it with wrk from a
# second process (keep-alive, POST distance tool calls). Bounded in time.
#
#   bench/load/run.sh [BUILD_DIR] [DURATION_S] [CONNECTIONS] [WRK_THREADS]
#
# Scenes: the VSI-Bench meta files under $GRAFT_SHARED_DIR (default: the
# shared/ folder beside the repository, as for the tests) when present (scene
# scene0207_02), else the bundled sample scene. Environment: CONFIG=FILE
# runs the server with another config (default: config/graft.json); SCENE,
# CLASS_A and CLASS_B pick the call.
set -euo pipefail

repo="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$repo/build}"
duration="${2:-10}"
connections="${3:-10}"
wrk_threads="${4:-2}"
server="$build/server/graft-server"
[ -x "$server" ] || { echo "no $server; build the graft-server target first" >&2; exit 1; }
command -v wrk >/dev/null || { echo "wrk is not installed (apt-get install wrk)" >&2; exit 1; }

work="$(mktemp -d)"
server_pid=""
cleanup() {
  if [ -n "$server_pid" ]; then kill -TERM "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

shared="${GRAFT_SHARED_DIR:-$repo/../shared}/data/vsibench/meta"
if [ -d "$shared" ]; then
  scenes=("$shared"); scene="${SCENE:-scene0207_02}"; class_a="${CLASS_A:-chair}"; class_b="${CLASS_B:-table}"
else
  scenes=("$repo/data/sample"); scene="${SCENE:-}"; class_a="${CLASS_A:-}"; class_b="${CLASS_B:-}"
fi

"$server" --config "${CONFIG:-$repo/config/graft.json}" --host 127.0.0.1 --port 0 --scenes "${scenes[@]}" >"$work/stdout" 2>"$work/server.log" &
server_pid=$!
for _ in $(seq 100); do grep -q "listening on" "$work/stdout" 2>/dev/null && break; sleep 0.1; done
url="$(grep -o 'http://[0-9.]*:[0-9]*' "$work/stdout")" || { cat "$work/server.log" >&2; exit 1; }
for _ in $(seq 300); do curl -sf "$url/ready" >/dev/null && break; sleep 0.1; done
curl -sf "$url/ready" >/dev/null || { echo "server never became ready" >&2; cat "$work/server.log" >&2; exit 1; }

# Without a given scene: the first loaded scene and its first two classes.
if [ -z "$scene" ]; then
  scene="$(curl -sf "$url/v1/scenes" | python3 -c 'import json,sys; print(json.load(sys.stdin)["scenes"][0]["id"])')"
fi
if [ -z "$class_a" ] || [ -z "$class_b" ]; then
  read -r class_a class_b < <(curl -sf "$url/v1/scenes/$scene" |
    python3 -c 'import json,sys; c=[x["label"] for x in json.load(sys.stdin)["classes"]]; print(c[0].replace(" ","_"), c[1].replace(" ","_"))')
fi

echo "server: $url ($(nproc) cores), scenes: ${scenes[*]}"
echo "call: POST /v1/scenes/$scene/tools/distance {class_a: $class_a, class_b: $class_b}"
curl -sf -X POST -H 'Content-Type: application/json' \
  -d "{\"class_a\": \"$class_a\", \"class_b\": \"$class_b\"}" "$url/v1/scenes/$scene/tools/distance"
echo
# The server's own CPU time (user + system) over the run, per call: less
# sensitive than calls/s to what else the shared cores are doing.
cpu_ticks() { awk '{print $14 + $15}' "/proc/$server_pid/stat"; }
ticks_before="$(cpu_ticks)"
SCENE="$scene" CLASS_A="$class_a" CLASS_B="$class_b" \
  timeout $((duration + 30)) wrk -t"$wrk_threads" -c"$connections" -d"${duration}s" --latency \
  -s "$repo/bench/load/post_distance.lua" "$url" | tee "$work/wrk.txt"
ticks_after="$(cpu_ticks)"
calls="$(grep -o 'calls: [0-9]*' "$work/wrk.txt" | grep -o '[0-9]*$')"
echo "server CPU per call: $(awk -v t=$((ticks_after - ticks_before)) -v hz="$(getconf CLK_TCK)" -v n="$calls" \
  'BEGIN { printf "%.1f us", t / hz / n * 1e6 }')"
echo "access log lines written: $(grep -c ' /v1/scenes/' "$work/server.log")"
