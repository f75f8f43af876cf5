#!/bin/sh
# Usage: record_responses_test.sh SERVER_BINARY MOCK_BINARY SHARED_DIR
# Records the server's replies twice with scripts/record-responses.py and
# compares them: the recorder must stay deterministic, or it cannot prove two
# builds answer alike. Without the shared questions it records the rest and
# says so, but fails under CI=true.
set -eu
if ! command -v python3 >/dev/null 2>&1; then
  if [ "${CI:-}" = "true" ]; then echo "FAILED: CI=true but python3 is missing"; exit 1; fi
  echo "skipped: python3 is missing (scripts/install-deps.sh installs it)"
  exit 77
fi
server="$1"
mock="$2"
GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR:-$3}"
export GRAFT_SHARED_DIR
if [ ! -d "$GRAFT_SHARED_DIR/data/vsibench/questions" ]; then
  if [ "${CI:-}" = "true" ]; then
    echo "FAILED: CI=true but the shared questions are missing under $GRAFT_SHARED_DIR (set GRAFT_SHARED_DIR)"
    exit 1
  fi
  echo "note: no shared questions under $GRAFT_SHARED_DIR; recording without them"
fi
recorder="$(dirname "$0")/../../scripts/record-responses.py"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
python3 "$recorder" "$server" "$dir/first.json" --mock-model "$mock"
python3 "$recorder" "$server" "$dir/second.json" --mock-model "$mock"
python3 "$recorder" --compare "$dir/first.json" "$dir/second.json"
