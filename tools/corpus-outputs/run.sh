#!/usr/bin/env bash
# Writes what `wrlc check`, `encode`, `decode` and `stats` answer on every file of the corpus into
# OUT (one file per command and corpus file), so that two builds can be compared byte for byte:
#   tools/corpus-outputs/run.sh WRLC OUT
#   diff -r OUT.before OUT.after
# A refactoring must leave the outputs as they are (issue 12); a change names its test.
set -uo pipefail
wrlc=$(realpath "$1")
out=$2
corpus=$(realpath "$(dirname "$0")/../../../shared/corpus")
rm -rf "$out" && mkdir -p "$out"
out=$(realpath "$out")
cd "$corpus"
find . -type f \( -name '*.wrl' -o -name '*.x3dv' -o -name '*.wrz' -o -name '*.wrl.gz' \) | sort |
  while read -r f; do
    rel=${f#./}
    dir="$out/$rel.d"
    mkdir -p "$dir"
    "$wrlc" check "$f" >"$dir/check" 2>&1; echo "exit $?" >>"$dir/check"
    "$wrlc" check --format json "$f" >"$dir/check.json" 2>&1
    "$wrlc" stats "$f" >"$dir/stats" 2>&1; echo "exit $?" >>"$dir/stats"
    "$wrlc" encode "$f" -o "$dir/encoded.wrl" >"$dir/encode.log" 2>&1; echo "exit $?" >>"$dir/encode.log"
    "$wrlc" encode --json "$f" -o "$dir/encoded-json.wrl" >"$dir/encode.json" 2>&1
    "$wrlc" encode --lossless --force "$f" -o "$dir/lossless.wrl" >"$dir/lossless.log" 2>&1
    if [ -f "$dir/encoded.wrl" ]; then
      "$wrlc" decode "$dir/encoded.wrl" -o "$dir/decoded.wrl" >"$dir/decode.log" 2>&1; echo "exit $?" >>"$dir/decode.log"
    fi
    rm -f "$dir/encoded-json.wrl"
    # The output folder's own name is not part of the answer.
    sed -i "s|$out|OUT|g" "$dir"/*.log "$dir"/*.json
  done
echo "wrote $out"
