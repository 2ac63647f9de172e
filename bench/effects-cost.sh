#!/usr/bin/env bash
# What an effect costs: each scene rendered with the effect off and on, `render --stats`'s
# median frame time for both, in one run on one machine, and their ratio (bench/README.md).
#   bench/effects-cost.sh [BUILD_DIR] [REPEAT]     (defaults: build, 9)
# The scenes are written here, so the table needs nothing but the binary.
set -euo pipefail
build=${1:-build}
repeat=${2:-9}
triview="$build/triview"
[ -x "$triview" ] || { echo "effects-cost: no $triview (build first)" >&2; exit 2; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

# name, effects field with the effect off, with it on, the scene around "EFFECTS"
field='{
  "camera": {"position": [0, 12, 60], "target": [0, 0, -200], "fov_y": 50, "width": 1280, "height": 720, "far": 2000},
  "effects": EFFECTS,
  "objects": [{"mesh": "builtin:tree", "bake": {"res": 128},
               "instances": {"random": {"count": 100000, "seed": 4, "min": [-600, 0, -1800], "max": [600, 0, 40]}}}],
  "lod": {"splat_below": 2, "billboard_below": 40},
  "render": {"background": [0.55, 0.65, 0.8, 1]}
}'
crowd='{
  "camera": {"position": [0, 7, 46], "target": [0, 0.5, 0], "fov_y": 50, "width": 1280, "height": 720, "far": 300},
  "effects": EFFECTS,
  "crowd": {"count": 65536, "area": {"min": [-128, -128], "max": [128, 40]}, "behavior": "walk", "seed": 1},
  "render": {"background": [0.55, 0.65, 0.8, 1]}
}'

# The median frame ms of `render --stats` for a scene.
frame_ms() {
  "$triview" render "$1" -o "$dir/frame.png" --stats --repeat "$repeat" 2>/dev/null |
    awk '$1 == "frame" { print $2; exit }'
}

median() { tr ' ' '\n' | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

row() { # label, effect, scene template, effects off, effects on
  local off="" on=""
  echo "${3//EFFECTS/$4}" >"$dir/off.json"
  echo "${3//EFFECTS/$5}" >"$dir/on.json"
  frame_ms "$dir/off.json" >/dev/null # warm-up: bake, atlas and kernel caches
  frame_ms "$dir/on.json" >/dev/null
  # Off and on in turn, three rounds: a slow spell of the machine falls on both.
  for _ in 1 2 3; do
    off+=" $(frame_ms "$dir/off.json")"
    on+=" $(frame_ms "$dir/on.json")"
  done
  awk -v l="$1" -v e="$2" -v a="$(echo $off | median)" -v b="$(echo $on | median)" \
    'BEGIN { printf "| %s | %s | %.1f | %.1f | %.2fx |\n", l, e, a, b, b / a }'
}

echo "| scene (1280x720; median of 3 rounds, each the median of $repeat frames) | effect | off ms | on ms | on / off |"
echo "|---|---|---|---|---|"
row "100K trees, splat below 2 px, billboard below 40" "crossfade 0.5" "$field" '{}' '{"crossfade": 0.5}'
row "100K trees" "occlusion (baked with the 3-view)" "$field" '{}' '{"occlusion": true}'
row "64K walkers (scenes/crowd.json's camera)" "crossfade 0.5" "$crowd" '{}' '{"crossfade": 0.5}'
row "64K walkers" "phong (against lambert)" "$crowd" '{"shading": "lambert"}' '{"shading": "phong"}'
row "64K walkers" "outputs depth, normal, instance_id" "$crowd" '{}' \
  '{"outputs": ["depth", "normal", "instance_id"]}'
