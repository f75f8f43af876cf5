#!/usr/bin/env bash
# `graft eval --backbone mllm` throughput against the project's mock model, at
# concurrency 1 and 32 (numbers in bench/README.md).
#   bench/eval_throughput.sh [BUILD_DIR] [QUESTIONS] [MODEL_DELAY_MS]
# QUESTIONS ScanQA-format questions over the sample apartment (the four of
# tests/clients/fixtures/scanqa_apartment.json, cycled with fresh ids); the
# mock model answers each after MODEL_DELAY_MS (0: at once).
set -euo pipefail
build=${1:-build}
count=${2:-400}
delay=${3:-0}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

python3 - "$root/tests/clients/fixtures/scanqa_apartment.json" "$count" > "$work/questions.json" <<'PY'
import json, sys
base = json.load(open(sys.argv[1]))
out = []
for i in range(int(sys.argv[2])):
    q = dict(base[i % len(base)])
    q["question_id"] = "bench-%d" % i
    out.append(q)
json.dump(out, sys.stdout)
PY

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
mock_port=$(free_port)
"$build/tests/mock_model/mock-model-server" --port "$mock_port" > "$work/mock.log" 2>&1 &
pids+=($!)
server_port=$(free_port)
GRAFT__MODEL__BASE_URL="http://127.0.0.1:$mock_port/v1" "$build/server/graft-server" \
  --config "$root/config/graft.json" --scenes "$root/data/sample" --port "$server_port" > "$work/server.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  curl -sf "localhost:$server_port/ready" > /dev/null && curl -sf "localhost:$mock_port/v1/models" > /dev/null && break
  sleep 0.1
done
if [ "$delay" -gt 0 ]; then
  reply="{\"fault\": \"delay\", \"ms\": $delay, \"text\": \"Silver.\"}"
else
  reply='{"text": "Silver."}'
fi
curl -sf -H 'Content-Type: application/json' -d "$reply" "localhost:$mock_port/_mock/default" > /dev/null

for n in 1 32; do
  "$build/clients/cli/graft" eval --server "http://127.0.0.1:$server_port" --benchmark scanqa --backbone mllm \
    --concurrency "$n" --output "$work/run-$n" "$work/questions.json" 2> /dev/null | tail -1
done
