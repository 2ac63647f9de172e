#!/usr/bin/env bash
# Hashes every image, EXR and CSV that the test suite and a fixed set of commands write, so
# that a change meant to leave behaviour alone (a refactor, a move) can be shown to: run it
# before and after, then `diff` the two lists.
#   scripts/output-hashes.sh BUILD_DIR OUT_DIR     writes OUT_DIR/hashes.txt
# Left out, as they differ run to run: files holding timings (bench CSVs, the view's HUD
# screenshot) and the frames a batch wrote before a test's signal stopped it.
set -euo pipefail
build=$(cd "$1" && pwd)
out=$(mkdir -p "$2" && cd "$2" && pwd)
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
exe="$build/triview"
rm -rf "$out/suite" "$out/commands"
mkdir -p "$out/suite" "$out/commands"

# The suite, every test in one process tree; its temporary directories are kept.
echo "== the suite" >&2
TMPDIR="$out/suite" ctest --test-dir "$build" -j"$(nproc)" >"$out/suite.log" 2>&1 || {
  echo "the suite failed: see $out/suite.log" >&2
  exit 1
}

echo "== commands" >&2
c="$out/commands"
"$exe" demo -o "$c/demo-crowd.png" >/dev/null
"$exe" demo --scene impostors -o "$c/demo-impostors.png" >/dev/null
"$exe" demo --scene impostors -o "$c/demo-impostors.exr" >/dev/null
"$exe" render "$root/scenes/crowd.json" -o "$c/crowd.exr" --frame 7 >/dev/null
"$exe" render "$root/scenes/crowd.json" -o "$c/crowd-raster.exr" --path raster --frame 7 >/dev/null
"$exe" render "$root/scenes/crowd.json" -o "$c/crowd-present.png" --present >/dev/null
"$exe" render "$root/scenes/crowd.json" -o "$c/batch-%03d.png" --frames 0-3 --width 320 --height 180 >/dev/null
for name in sphere torus aircraft tree thin_plate; do
  "$exe" bake "builtin:$name" -o "$c/$name.exr" --res 64 >/dev/null
done
"$exe" bake builtin:torus --true-impostor -o "$c/torus-ti.exr" --res 64 >/dev/null
"$exe" bake builtin:walker --billboard -o "$c/walker-atlas.exr" --slices 4 --stacks 2 --frames 2 --cell 16 >/dev/null
cat >"$c/objects.json" <<JSON
{"camera": {"position": [3, 2.5, 6], "target": [0, 0.3, 0], "width": 256, "height": 192},
 "lights": [{"direction": [-0.4, -1, -0.3]}],
 "effects": {"shading": "phong", "outputs": ["color", "depth", "normal", "iterations", "instance_id"]},
 "objects": [{"mesh": "builtin:torus", "bake": {"res": 64}, "instances": {"grid": {"count": [2, 1, 2]}}},
             {"mesh": "builtin:aircraft", "bake": {"res": 48}, "transform": {"translate": [0, 1.5, 0]}}]}
JSON
"$exe" render "$c/objects.json" -o "$c/objects.exr" --heat-map "$c/objects-heat.png" >/dev/null
"$exe" render "$c/objects.json" -o "$c/objects-raster.exr" --path raster >/dev/null
"$exe" compare "$c/objects.json" -o "$c/compare" >/dev/null
(cd "$c" && "$exe" info torus.exr >info-torus.txt && "$exe" info walker-atlas.exr >info-atlas.txt)

cd "$out"
# Temporary directories end in the test process's id: drop it so two runs line up.
find suite commands -type f \( -name '*.png' -o -name '*.exr' -o -name '*.csv' -o -name '*.tif' \
  -o -name '*.jpg' -o -name '*.txt' \) -print0 | xargs -0 sha256sum |
  sed -E 's#(triview-test-[^/ ]*)-[0-9]+/#\1/#' | grep -vE 'bench.*\.csv$|-signal/|view-hud/' |
  sort -k2 >hashes.txt
echo "$(wc -l <hashes.txt) files hashed into $out/hashes.txt" >&2
