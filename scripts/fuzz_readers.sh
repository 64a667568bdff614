#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/, torch-free) and runs each for SECONDS
# (default 600) with a 2 GB RSS limit, JOBS at a time (default 2), from seed corpora made here:
# truncated files of the shared KITTI data (never copied into the repository), a simulated
# nuScenes and V2X dataset, and the presets. Prints, per target: seconds, executions, crashes.
# usage: bash scripts/fuzz_readers.sh [SECONDS] [JOBS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-600}
JOBS=${2:-2}
shift $(( $# > 2 ? 2 : $# )) || true
TARGETS=("$@")
if [ ${#TARGETS[@]} -eq 0 ]; then
  TARGETS=(kitti_detections kitti_labels kitti_calib kitti_seqmap kitti_tracking_file nuscenes_submission
           nuscenes_tables v2x preset safetensors tokenizer)
fi
B=build-fuzz
cmake -S . -B $B -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release -DNOVA_BUILD_FUZZERS=ON \
  -DNOVA_WITH_TORCH=OFF -DNOVA_BUILD_TESTS=OFF > /dev/null
cmake --build $B -j2 --target $(printf 'fuzz_%s ' "${TARGETS[@]}") > $B/fuzz_build.log 2>&1 || { tail -20 $B/fuzz_build.log; exit 1; }
[ -x build/apps/nova/nova ] || { echo "build nova first (the seed corpora are simulated with it)"; exit 1; }

C=$B/corpus
rm -rf $C && mkdir -p $C
K=../shared/data/kitti-tracking-train
mkdir -p $C/{kitti_detections,kitti_labels,kitti_calib,kitti_seqmap,kitti_tracking_file,nuscenes_submission,nuscenes_tables,v2x,preset}
if [ -d $K ]; then
  i=0
  for f in $K/detections/pointrcnn/*/00{00,02,05}.txt; do head -40 "$f" > $C/kitti_detections/$((i++)); done
  for f in $K/label_02/00{00,02,05}.txt; do head -40 "$f" > $C/kitti_labels/$((i++)); head -40 "$f" > $C/kitti_tracking_file/$((i++)); done
  for f in $K/calib/00{00,02,05}.txt; do cp "$f" $C/kitti_calib/$((i++)); done
  cp $K/seqmap.txt $C/kitti_seqmap/0
fi
SIM=$(mktemp -d)
trap 'rm -rf "$SIM"' EXIT
build/apps/nova/nova simulate --preset configs/sim/nuscenes.yaml --format nuscenes --scenes 1 --out $SIM/nus --quiet > /dev/null
build/apps/nova/nova track --config configs/nuscenes.yaml --data $SIM/nus --detector sim_ov --out $SIM/nus_res --quiet
cp $SIM/nus_res/tracking_submission.json $C/nuscenes_submission/0
for t in $SIM/nus/*/*.json; do head -c 3000 "$t" > $C/nuscenes_tables/$(basename "$t"); done
build/apps/nova/nova simulate --preset configs/sim/v2x.yaml --format v2x --scenes 1 --out $SIM/v2x --quiet > /dev/null 2>&1 || true
# The first 20 files (sorted; a `find | head` pipe would end in SIGPIPE under pipefail once there are more).
mapfile -t v2x_files < <(find $SIM/v2x -name '*.json' | sort)
for f in "${v2x_files[@]:0:20}"; do head -c 3000 "$f" > $C/v2x/$(basename "$(dirname "$f")")_$(basename "$f"); done
cp configs/*.yaml configs/sim/*.yaml $C/preset/ 2>/dev/null || true
for t in safetensors tokenizer; do mkdir -p $C/$t; cp fuzz/corpus/$t/* $C/$t/ 2>/dev/null || true; done

run_one() {
  local t=$1 log=$B/fuzz_$1.log
  # Only this run's findings count: artifacts of earlier runs are moved aside (kept, not counted).
  if [ -d $B/artifacts/$t ] && [ -n "$(ls -A $B/artifacts/$t)" ]; then
    mkdir -p $B/artifacts-old/$t && mv $B/artifacts/$t/* $B/artifacts-old/$t/
  fi
  mkdir -p $B/artifacts/$t
  $B/fuzz/fuzz_$t -max_total_time=$SECONDS_EACH -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix=$B/artifacts/$t/ $C/$t > $log 2>&1
  local rc=$? execs crashes
  execs=$(grep -m1 'stat::number_of_executed_units' $log | awk '{print $2}')
  crashes=$(ls $B/artifacts/$t | wc -l)
  printf "%-22s %5ss  %10s execs  %3s crashes  (exit %d)\n" "$t" "$SECONDS_EACH" "${execs:-?}" "$crashes" "$rc"
}
export -f run_one
export B C SECONDS_EACH
printf '%s\n' "${TARGETS[@]}" | xargs -P "$JOBS" -I{} bash -c 'run_one {}'
