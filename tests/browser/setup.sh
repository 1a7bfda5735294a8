#!/usr/bin/env bash
# Installs what the X_ITE end-to-end test (server/cli/tests/browser_xite.rs) and the benchmark
# (tests/browser/bench.mjs) need: Debian's chromium (when /usr/bin/chromium is missing) and the
# npm packages pinned in package-lock.json (x_ite, puppeteer-core, pngjs) into
# tests/browser/node_modules (git-ignored). puppeteer-core downloads no browser of its own.
set -euo pipefail
cd "$(dirname "$0")"
if [ ! -x /usr/bin/chromium ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends chromium >/dev/null
fi
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  npm ci --no-audit --no-fund --loglevel=error >/dev/null
fi
echo "chromium: $(dpkg-query -W -f='${Version}' chromium 2>/dev/null); node: $(node --version);" \
  "x_ite: $(node -p "require('./node_modules/x_ite/package.json').version");" \
  "puppeteer-core: $(node -p "require('./node_modules/puppeteer-core/package.json').version");" \
  "pngjs: $(node -p "require('./node_modules/pngjs/package.json').version")"
