#!/usr/bin/env bash
# Installs the independent parsers used by the end-to-end tests into tests/e2e/.tools and
# tests/e2e/node_modules (both git-ignored): Castle's tovrmlx3d from Debian's view3dscene
# package (unpacked, not installed), and three.js for its VRMLLoader.
set -euo pipefail
cd "$(dirname "$0")"
if [ ! -x .tools/usr/bin/tovrmlx3d ]; then
  mkdir -p .tools/deb
  (cd .tools/deb && apt-get download view3dscene >/dev/null 2>&1 || { apt-get update >/dev/null && apt-get download view3dscene >/dev/null; })
  dpkg -x .tools/deb/view3dscene_*.deb .tools
fi
if [ ! -d node_modules/three ]; then
  npm install --no-audit --no-fund >/dev/null
fi
echo "tovrmlx3d: $(.tools/usr/bin/tovrmlx3d --version 2>&1 | head -1); three: $(node -p "require('./node_modules/three/package.json').version")"

# The editor packages' tests (server/cli/tests/editor_packages.rs and vscode_bundle) load the
# VS Code extension with vscode-languageclient, bundle it with esbuild, package it with vsce and
# tokenize with its grammar under vscode-textmate (with tm-grammars' JavaScript grammar): all
# from editors/vscode/package-lock.json.
vscode=../../editors/vscode
if [ ! -f "$vscode/node_modules/@vscode/vsce/package.json" ] || [ ! -f "$vscode/node_modules/esbuild/package.json" ] || [ ! -f "$vscode/node_modules/vscode-textmate/package.json" ] || [ "$vscode/package-lock.json" -nt "$vscode/node_modules/.package-lock.json" ]; then
  (cd "$vscode" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
fi
version() { node -p "require('$vscode/node_modules/$1/package.json').version"; }
echo "vsce: $(version @vscode/vsce); esbuild: $(version esbuild); vscode-languageclient: $(version vscode-languageclient); vscode-textmate: $(version vscode-textmate)"
