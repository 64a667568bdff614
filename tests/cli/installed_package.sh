#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then the example under examples/online_tracker/ built
# as a separate CMake project with find_package(nova): it must build, and its frame-by-frame
# output of a shared KITTI sequence must equal `nova track`'s, byte for byte; and the installed
# `nova` binary runs. Usage: installed_package.sh NOVA_BINARY SRC_DIR SHARED_DATA_DIR
set -euo pipefail
NOVA="$1"; SRC="$2"; DATA="$3/kitti-tracking-train"
BUILD="$(cd "$(dirname "$NOVA")/../.." && pwd)"
[ -d "$DATA" ] || { echo "skip: no shared KITTI data"; exit 77; }
TMP="$(mktemp -d "${TMPDIR:-/tmp}/nova-install.XXXXXX")"
trap 'rm -rf "$TMP"' EXIT
cmake --install "$BUILD" --prefix "$TMP/prefix" > "$TMP/install.log"
test -f "$TMP/prefix/include/nova/nova.hpp"
test -f "$TMP/prefix/lib/cmake/nova/novaConfig.cmake" || test -n "$(find "$TMP/prefix" -name novaConfig.cmake)"
cmake -S "$SRC/examples/online_tracker" -B "$TMP/ex" -DCMAKE_PREFIX_PATH="$TMP/prefix" -DCMAKE_BUILD_TYPE=Release > "$TMP/cfg.log"
cmake --build "$TMP/ex" -j2 > "$TMP/build.log"
"$TMP/ex/online_tracker" "$SRC/configs/kitti.yaml" "$DATA" 0005 "$TMP/ex_out" > "$TMP/frames.txt"
grep -q '^frame 0: ' "$TMP/frames.txt"
"$NOVA" track --config "$SRC/configs/kitti.yaml" --data "$DATA" --sequences 0005 --out "$TMP/cli_out" --quiet
cmp "$TMP/ex_out/0005.txt" "$TMP/cli_out/0005.txt"
"$TMP/prefix/bin/nova" version | grep -q '^nova '
echo "ok: example built against the installed package; 0005 identical to nova track ($(wc -l < "$TMP/ex_out/0005.txt") rows)"
