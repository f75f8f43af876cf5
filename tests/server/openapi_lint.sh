#!/bin/sh
# Usage: openapi_lint.sh OPENAPI_DIR. Exit 77 (ctest: skipped) when the pinned
# linter is not installed; CI runs `npm ci --prefix openapi` first.
dir="$1"
if [ ! -x "$dir/node_modules/.bin/redocly" ]; then
  echo "skipped: $dir/node_modules is missing; run: npm ci --prefix $dir"
  exit 77
fi
exec npm --prefix "$dir" run lint
