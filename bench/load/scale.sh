#!/usr/bin/env bash
# Serving at scale: graft-server against the traffic a deployment sees, next to
# a bare cpp-httplib constant-reply server (the floor) measured in the same run.
# wrk and the Python clients (bench/load/clients.py) run as separate processes.
#
#   bench/load/scale.sh [BUILD_DIR] [DURATION_S]
#
# Phases (tool call: POST distance on the bundled sample scene, 8 keep-alive
# connections; /health: 1 connection):
#   floor     the floor server, tool-call path and /health
#   base      graft-server alone
#   (a) idle  the same tool calls while 256 other keep-alive connections sit idle,
#             and 50 fresh connections timed to their first reply
#   (b) model 200 concurrent /v1/answer (backbone mllm) against the mock model
#             taking 2 s, while wrk drives tool calls and /health
#   (c) slow  /health while 64 clients trickle their request one byte per 0.5 s
# Every latency is also given as a ratio to the floor's.
set -euo pipefail

repo="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$repo/build}"
duration="${2:-8}"
server="$build/server/graft-server"
floor="$build/bench/load-floor-server"
mock="$build/tests/mock_model/mock-model-server"
clients="$repo/bench/load/clients.py"
for b in "$server" "$floor" "$mock"; do
  [ -x "$b" ] || { echo "no $b; build graft-server, load-floor-server and mock-model-server" >&2; exit 1; }
done
command -v wrk >/dev/null || { echo "wrk is not installed (apt-get install wrk)" >&2; exit 1; }

work="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

# Starts "$@" with stdout to $work/$name.out; waits for "listening on"; sets port.
start() {
  local name="$1"; shift
  "$@" >"$work/$name.out" 2>"$work/$name.err" &
  pids+=($!)
  for _ in $(seq 200); do grep -q "listening on" "$work/$name.out" 2>/dev/null && break; sleep 0.05; done
  port="$(grep -o 'listening on [^ ]*' "$work/$name.out" | grep -o '[0-9]*$')" ||
    { echo "$name did not start" >&2; cat "$work/$name.err" >&2; exit 1; }
}

# wrk's p50, p99 (ms), requests/s and errors from its --latency output.
summary() {
  awk '
    function ms(v) { if (v ~ /us$/) return v / 1000; if (v ~ /ms$/) return v + 0; if (v ~ /s$/) return v * 1000; return v }
    $1 == "50%" { p50 = ms($2) } $1 == "99%" { p99 = ms($2) }
    $1 == "Requests/sec:" { rps = $2 }
    /Socket errors/ { errors = $0; sub(/.*Socket errors: /, "", errors) }
    /Non-2xx/ { non2xx = $NF }
    END { printf "%.3f %.3f %.0f %s|%s\n", p50, p99, rps, (errors == "" ? "none" : errors), (non2xx == "" ? 0 : non2xx) }' "$1"
}

# run_wrk NAME CONNECTIONS URL [LUA] -> $work/NAME.wrk
run_wrk() {
  local name="$1" connections="$2" url="$3" script="${4:-}"
  timeout $((duration + 30)) wrk -t1 -c"$connections" -d"${duration}s" --timeout 5s --latency \
    ${script:+-s "$script"} "$url" >"$work/$name.wrk"
}

report() {  # report LABEL NAME FLOOR_NAME
  read -r p50 p99 rps rest < <(summary "$work/$2.wrk")
  read -r fp50 fp99 _ _ < <(summary "$work/$3.wrk")
  printf "%-34s p50 %7.3f ms (%5.1fx floor)  p99 %7.3f ms (%5.1fx floor)  %6s req/s  errors: %s\n" \
    "$1" "$p50" "$(echo "$p50 / $fp50" | bc -l)" "$p99" "$(echo "$p99 / $fp99" | bc -l)" "$rps" "$rest"
}

start mock "$mock" --port 0 --threads 300
mock_port="$port"
curl -sf -X POST -H 'Content-Type: application/json' -d '{"fault": "delay", "ms": 2000, "text": "(C) front-left."}' \
  "http://127.0.0.1:$mock_port/_mock/default" >/dev/null
# Keep-alive 60 s so that idle connections stay open unless the server needs their workers.
start graft "$server" --config "${CONFIG:-$repo/config/graft.json}" --host 127.0.0.1 --port 0 \
  --scenes "$repo/data/sample" --set "model.base_url=http://127.0.0.1:$mock_port/v1" \
  --set server.keep_alive_timeout_s=60
graft="http://127.0.0.1:$port"
for _ in $(seq 300); do curl -sf "$graft/ready" >/dev/null && break; sleep 0.1; done
workers="$("$server" --config "${CONFIG:-$repo/config/graft.json}" --print-config |
  python3 -c 'import json,sys; c=json.load(sys.stdin); print(c["server"]["threads"]+c["model"]["max_concurrent"]+c["model"]["max_queue"], c["model"]["max_concurrent"], c["model"]["max_queue"], c["server"]["threads"])')"
read -r pool max_concurrent max_queue threads <<<"$workers"
start floor "$floor" "$pool"
floor_url="http://127.0.0.1:$port"

export SCENE=apartment CLASS_A=sofa CLASS_B=tv
tool="$repo/bench/load/post_distance.lua"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "graft-server: $pool workers (server.threads $threads + model.max_concurrent $max_concurrent + model.max_queue $max_queue); floor: $pool workers"

run_wrk floor_tool 8 "$floor_url" "$tool"
run_wrk floor_health 1 "$floor_url/health"
run_wrk base_tool 8 "$graft" "$tool"
run_wrk base_health 1 "$graft/health"
report "floor: tool path, 8 conn" floor_tool floor_tool
report "base: tool calls, 8 conn" base_tool floor_tool
report "base: /health, 1 conn" base_health floor_health

# (a) 256 idle keep-alive connections beside the 8 active ones.
python3 "$clients" idle "${graft##*:}" 256 >"$work/idle.out" &
idle_pid=$!; pids+=("$idle_pid")
for _ in $(seq 200); do grep -q ready "$work/idle.out" && break; sleep 0.05; done
run_wrk idle_tool 8 "$graft" "$tool"
report "(a) tool calls + 256 idle" idle_tool floor_tool
python3 "$clients" fresh "${graft##*:}" 50
kill -TERM "$idle_pid"; wait "$idle_pid" || true
cat "$work/idle.out" | grep closed

# (b) 200 concurrent model calls against a 2 s model.
curl -sf -X POST "http://127.0.0.1:$mock_port/_mock/reset" -H 'Content-Type: application/json' -d '{}' >/dev/null
curl -sf -X POST -H 'Content-Type: application/json' -d '{"fault": "delay", "ms": 2000, "text": "(C) front-left."}' \
  "http://127.0.0.1:$mock_port/_mock/default" >/dev/null
body='{"scene_id": "apartment", "backbone": "mllm", "question": "If I am standing by the sofa and facing the tv, is the stove to my front-left, front-right, back-left, or back-right?", "options": ["A. back-right", "B. front-right", "C. front-left", "D. back-left"]}'
python3 "$clients" answers "${graft##*:}" 200 "$body" >"$work/answers.out" &
answers_pid=$!; pids+=("$answers_pid")
sleep 0.5
run_wrk model_tool 8 "$graft" "$tool" &
tool_pid=$!
run_wrk model_health 1 "$graft/health"
wait "$tool_pid"
wait "$answers_pid" || true
report "(b) tool calls + 200 answers" model_tool floor_tool
report "(b) /health + 200 answers" model_health floor_health
cat "$work/answers.out"
# The server's own view (access log: "<time> <method> <path> <status> <ms>ms <request id>",
# the latency from first byte to last byte written).
grep ' /v1/answer ' "$work/graft.err" | awk '{ ms = $(NF-1); sub(/ms$/, "", ms); s = $(NF-2); n[s]++; if (ms + 0 > max[s]) max[s] = ms + 0 }
  END { for (s in n) printf "server side: /v1/answer %s x%d, slowest %.1f ms\n", s, n[s], max[s] }'
curl -sf "http://127.0.0.1:$mock_port/_mock/requests" | python3 -c '
import json, sys
arrivals = sorted(r["arrival_ms"] for r in json.load(sys.stdin)["requests"] if r["path"] == "/v1/chat/completions")
most = max((sum(1 for b in arrivals if a - 2000 < b <= a) for a in arrivals), default=0)
print("model calls: %d, most in flight at once: %d" % (len(arrivals), most))'

# (c) 64 trickling clients.
python3 "$clients" trickle "${graft##*:}" 64 0.5 >"$work/trickle.out" &
trickle_pid=$!; pids+=("$trickle_pid")
sleep 1
run_wrk slow_health 1 "$graft/health"
kill -TERM "$trickle_pid"; wait "$trickle_pid" || true
report "(c) /health + 64 trickling" slow_health floor_health
grep "cut off" "$work/trickle.out" || true
echo "graft-server resident memory: $(awk '/VmRSS/ {print $2 / 1024 " MB"}' /proc/"${pids[1]}"/status), threads $(ls /proc/"${pids[1]}"/task | wc -l)"
