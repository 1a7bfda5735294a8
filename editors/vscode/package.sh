#!/usr/bin/env bash
# Packages the VS Code extension for one platform, with its own wrlc server inside:
#
#   bash package.sh [--server PATH] [--target TARGET] [--out FILE.vsix]
#
# Without --server it builds the release binary (`cargo build --release -p wrlc`) and takes
# that. The binary is copied to server/wrlc (stripped when `strip` is there), the extension and
# its language client are bundled into dist/extension.js (npm's vscode:prepublish), and
# `vsce package --target TARGET` writes the .vsix. TARGET defaults to this machine's platform
# (linux-x64, linux-arm64, darwin-x64, darwin-arm64); the binary must be built for it.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"

server=""
target=""
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --server) server="$2"; shift 2 ;;
    --target) target="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "package.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done

if [ -z "$target" ]; then
  case "$(uname -s)" in
    Linux) os=linux ;;
    Darwin) os=darwin ;;
    *) echo "package.sh: no VS Code target for $(uname -s); give --target" >&2; exit 2 ;;
  esac
  case "$(uname -m)" in
    x86_64|amd64) arch=x64 ;;
    aarch64|arm64) arch=arm64 ;;
    armv7l) arch=armhf ;;
    *) echo "package.sh: no VS Code target for $(uname -m); give --target" >&2; exit 2 ;;
  esac
  target="$os-$arch"
fi

if [ -z "$server" ]; then
  (cd "$root" && cargo build --release -p wrlc)
  target_dir="$(cd "$root" && cargo metadata --format-version 1 --no-deps | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>console.log(JSON.parse(s).target_directory))')"
  server="$target_dir/release/wrlc"
fi
if [ ! -x "$server" ]; then
  echo "package.sh: $server is not an executable wrlc" >&2
  exit 1
fi

cd "$here"
if [ ! -x node_modules/.bin/vsce ] || [ ! -x node_modules/.bin/esbuild ]; then
  npm ci --no-audit --no-fund --loglevel=error
fi

# The server the extension starts when wrlc.server.path is empty (extension.js, BUNDLED_SERVER).
rm -rf server
mkdir server
cp "$server" server/wrlc
chmod 755 server/wrlc
if command -v strip >/dev/null 2>&1; then
  strip server/wrlc
fi
echo "bundled server: $(server/wrlc --version) ($(wc -c < server/wrlc | tr -d ' ') bytes)"

# vsce runs `npm run vscode:prepublish` (the esbuild bundle) before it packages.
args=(package --target "$target")
if [ -n "$out" ]; then
  args+=(--out "$out")
fi
npx --no-install vsce "${args[@]}"
