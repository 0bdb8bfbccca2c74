#!/usr/bin/env bash
# Runs view.test.mjs, saying what is missing instead of failing obscurely: node, chromium, or npm ci's packages.
set -euo pipefail
cd "$(dirname "$0")"
command -v node >/dev/null || { echo "browser test: node is not installed (tools/test.sh installs nodejs)" >&2; exit 1; }
chromium=${ARM_CHROMIUM:-/usr/bin/chromium}
[ -x "$chromium" ] || { echo "browser test: no $chromium (tools/test.sh installs Debian's chromium)" >&2; exit 1; }
[ -d node_modules/playwright-core ] || { echo "browser test: run 'npm ci' in tests/browser first (tools/test.sh does)" >&2; exit 1; }
exec node --test --test-reporter=spec view.test.mjs
