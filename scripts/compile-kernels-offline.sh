#!/usr/bin/env bash
# Compiles every OpenCL program under kernels/ offline, with clang's OpenCL C 1.2 front end for
# GPU targets (SPIR, NVIDIA's PTX, AMD's GCN), in the variants the host builds: whatever only
# PoCL accepts (a builtin, an extension, a conversion PoCL lets pass) fails here, on a machine
# without a GPU. Syntax and semantics only (no device code is run or linked).
#   scripts/compile-kernels-offline.sh     exit 0 all compile, 1 some do not, 77 no clang
# CLANG names the compiler; by default clang-14, Debian 12's. JOBS sets the parallelism.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

clang=${CLANG:-}
if [ -z "$clang" ]; then
  for candidate in clang-14 clang; do
    if command -v "$candidate" >/dev/null; then
      clang=$candidate
      break
    fi
  done
fi
if [ -z "$clang" ]; then
  echo "skipped: no clang (apt-get install clang-14) to compile the kernels for a GPU target"
  exit 77
fi

# The build options of each program, as the host sets them (host/render, bake/, host/cl's
# device parameters). An axis is NAME=v1,v2,...; axes before '|' are crossed with each other
# in full; the rest go one at a time (each value with the others at their first value), and
# all together at their last values. That crosses what selects a code path (technique,
# shading, depth pass) and reaches every value of every option without thousands of builds.
# An axis written '@NAME=v' applies only to the programs listed with it.
variants_of() {
  case "$1" in
    bake/bake.cl | crowd/crowd_update.cl | crowd/crowd_compact.cl | metrics/flip.cl) echo "|" ;;
    bake/edt.cl) echo "| EDT_COLUMN_BLOCK=1,32" ;; # column blocks per device (device_parameters)
    crowd/crowd_lod.cl) echo "LOD_MAP=0,1 | CROWD_SCALE=0,1 CROSSFADE=0,1" ;;
    crowd/crowd_billboards.cl | crowd/crowd_geometry.cl)
      echo "DEPTH_PASS=0,1,2 SHADING=0,1,2 | ANIMATED=0,1 TINT=0,1 OUT_DEPTH=0,1 OUT_NORMAL=0,1" \
        "OUT_INSTANCE=0,1 CROWD_SMALL_BILLBOARD=32,0 CROWD_TEXEL_BITS=0,12 CROWD_SCALE=0,1 CROSSFADE=0,1"
      ;;
    crowd/crowd_bins.cl | crowd/crowd_tiles.cl | crowd/crowd_view_probe.cl)
      echo "DEPTH_PASS=0,1 SHADING=0,1,2 | ANIMATED=0,1 TINT=0,1 OUT_DEPTH=0,1 OUT_NORMAL=0,1" \
        "OUT_INSTANCE=0,1 CROWD_SMALL_BILLBOARD=32,0 CROWD_TEXEL_BITS=0,12 CROWD_SCALE=0,1 CROSSFADE=0,1"
      ;;
    threeview/threeview_bins.cl | threeview/fetch_step_bench.cl) echo "|" ;;
    threeview/threeview_trace.cl)
      # TRACE_STOP and TRACE_COUNT_BYTES: the variants `bench trace` counts the work with.
      echo "TECHNIQUE=0,1 SHADING=0,1,2 | TEXTURE=0,1 OUT_DEPTH=0,1 OUT_NORMAL=0,1 OUT_ITERATIONS=0,1" \
        "OUT_INSTANCE=0,1 CROSSFADE=0,1 OCCLUSION=0,1 TRACE_STOP=5,0,1,2,3,4 TRACE_COUNT_BYTES=0,1"
      ;;
    *) return 1 ;;
  esac
}

# Every variant of one program, one line of -D options each; with a second argument 'corners'
# only the crossed axes with the others all first and all last.
expand_variants() {
  local spec crossed single corners=${2:-}
  spec=$(variants_of "$1")
  crossed=${spec%%|*}
  single=${spec#*|}
  local lines=("")
  local axis name value values next line
  for axis in $crossed; do
    name=${axis%%=*}
    IFS=, read -r -a values <<<"${axis#*=}"
    next=()
    for line in "${lines[@]}"; do
      for value in "${values[@]}"; do next+=("$line -D$name=$value"); done
    done
    lines=("${next[@]}")
  done
  local first="" last="" singles=()
  for axis in $single; do
    name=${axis%%=*}
    IFS=, read -r -a values <<<"${axis#*=}"
    first+=" -D$name=${values[0]}"
    last+=" -D$name=${values[-1]}"
  done
  singles=("$first")
  [ "$last" != "$first" ] && singles+=("$last")
  [ -n "$corners" ] && single=""
  for axis in $single; do
    name=${axis%%=*}
    IFS=, read -r -a values <<<"${axis#*=}"
    for value in "${values[@]:1}"; do
      line=""
      local other other_values
      for other in $single; do
        IFS=, read -r -a other_values <<<"${other#*=}"
        if [ "${other%%=*}" = "$name" ]; then
          line+=" -D$name=$value"
        else
          line+=" -D${other%%=*}=${other_values[0]}"
        fi
      done
      [ "$line" != "$last" ] && singles+=("$line")
    done
  done
  for line in "${lines[@]}"; do
    for value in "${singles[@]}"; do echo "$line$value"; done
  done
}

# GPU targets: SPIR (what any vendor's driver may take in) in every variant, the two native
# targets in the corners (what differs between targets is which builtins and extensions they
# declare, not what the options select). Extensions a pass asks for only where the device reports them (64-bit atomics:
# DEPTH_PASS 0) are enabled for that variant alone; SPIR claims every extension itself.
targets=(spir64 nvptx64-nvidia-nvcl amdgcn-amd-amdhsa)
coverage_of() { [ "$1" = spir64 ] && echo "" || echo corners; }
target_flags() {
  case "$1" in
    amdgcn-amd-amdhsa) echo "-nogpulib" ;; # no ROCm device library: front end only
    *) echo "" ;;
  esac
}

programs=$(cd kernels && find . -name '*.cl' | sed 's|^\./||' | sort)
status=0
jobs_file=$(mktemp)
trap 'rm -f "$jobs_file"' EXIT
for program in $programs; do
  if ! variants_of "$program" >/dev/null; then
    echo "kernels/$program: no build variants listed in $0 (add the options the host builds it with)"
    status=1
    continue
  fi
  for axis in $(variants_of "$program" | tr -d '|'); do
    name=${axis%%=*}
    if ! grep -rqw -- "$name" kernels; then
      echo "kernels/$program: option $name appears nowhere under kernels/"
      status=1
    fi
  done
  for target in "${targets[@]}"; do
    while read -r options; do
      extra=$(target_flags "$target")
      case " $options " in
        *" -DDEPTH_PASS=0 "*) extra+=" -Xclang -cl-ext=+cl_khr_int64_base_atomics,+cl_khr_int64_extended_atomics" ;;
      esac
      echo "$target|$program|$extra $options" >>"$jobs_file"
    done < <(expand_variants "$program" "$(coverage_of "$target")")
  done
done

compile_one() { # target|program|options
  local target=${1%%|*} rest=${1#*|}
  local program=${rest%%|*} options=${rest#*|}
  # shellcheck disable=SC2086
  if ! log=$("$CLANG_BIN" -target "$target" -cl-std=CL1.2 -Werror -fsyntax-only -Ikernels -x cl \
    $options "kernels/$program" 2>&1); then
    printf 'FAILED %s for %s with%s\n%s\n' "kernels/$program" "$target" "$options" "$log"
    return 1
  fi
}
export -f compile_one
export CLANG_BIN=$clang

count=$(wc -l <"$jobs_file")
echo "compiling $(echo "$programs" | wc -w) programs in $count builds ($(printf '%s ' "${targets[@]}")) with $clang"
if ! tr '\n' '\0' <"$jobs_file" | xargs -0 -P "${JOBS:-$(nproc)}" -I{} bash -c 'compile_one "$1"' _ {}; then
  status=1
fi
[ "$status" -eq 0 ] && echo "all compile"
exit "$status"
