#!/usr/bin/env bash
# One command for a new user: installs what is missing, builds, and starts the
# server on the bundled sample scene (extra arguments go to graft-server).
set -euo pipefail
cd "$(dirname "$0")/.."
GRAFT_WITH_DEV_TOOLS=0 scripts/install-deps.sh
scripts/build.sh --target graft-server
exec build/server/graft-server --config config/graft.json "$@"
