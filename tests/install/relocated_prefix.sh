#!/usr/bin/env bash
# Installs magchain into a temporary prefix, copies the prefix elsewhere and removes the
# original, and runs `magchain run quick --frames` from the copy, in a folder outside the
# source and build trees: the frames and the state stream must be bit-identical to those
# of the build tree's program with the same arguments, and the installed program must
# hold no path of the source or build tree (docs/install.md).
# Usage: relocated_prefix.sh BUILD_DIR BUILD_TREE_MAGCHAIN SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
built=$2
src=$(cd "$3" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cp -a "$tmp/prefix" "$tmp/moved"
rm -rf "$tmp/prefix"
installed="$tmp/moved/bin/magchain"
for tree in "$src" "$build"; do
  if grep -q -a -F "$tree" "$installed"; then
    echo "FAIL: the installed program holds the path $tree" >&2
    exit 1
  fi
done
[ -f "$tmp/moved/share/magchain/shaders/disc.vert" ] || { echo "FAIL: shaders not installed" >&2; exit 1; }
[ -f "$tmp/moved/share/magchain/scenarios/quick.toml" ] || { echo "FAIL: scenarios not installed" >&2; exit 1; }
# A quarter rotation of the quick scenario, small frames, no movie (ffmpeg): 26 frames.
# Without the overlay: it prints the measured steps/s, a wall-clock figure that differs
# from run to run even for one program in one folder.
args=(run quick --frames --quiet --set time.rotations=0.25 --set render.movie=false
      --set render.width=320 --set render.height=180 --set render.overlay.enabled=false)
cd "$tmp"
env -u MAGCHAIN_SHADER_DIR -u MAGCHAIN_DATA_DIR "$installed" "${args[@]}" --out "$tmp/installed_run"
env -u MAGCHAIN_SHADER_DIR -u MAGCHAIN_DATA_DIR "$built" "${args[@]}" --out "$tmp/build_run"
frames=$(ls "$tmp/installed_run/frames" | wc -l)
[ "$frames" -gt 0 ] || { echo "FAIL: no frames written" >&2; exit 1; }
[ -f "$tmp/installed_run/run.mcs" ] || { echo "FAIL: no state stream written" >&2; exit 1; }
for f in "$tmp/build_run/frames/"* "$tmp/build_run/run.mcs"; do
  rel=${f#"$tmp/build_run/"}
  cmp "$f" "$tmp/installed_run/$rel" || { echo "FAIL: $rel differs" >&2; exit 1; }
done
[ "$(ls "$tmp/build_run/frames" | wc -l)" = "$frames" ] || { echo "FAIL: frame counts differ" >&2; exit 1; }
echo "installed program relocated: $frames frames and run.mcs bit-identical to the build tree's"
