#!/usr/bin/env bash
# run_fuzz.sh CLANGXX SOURCE_DIR WORK_DIR TARGET SECONDS
# Builds the libFuzzer target fuzz_TARGET with clang (ASan + UBSan), seeds its corpus from the
# golden vectors in proto/vectors, and fuzzes for SECONDS. Fails on any crash.
set -euo pipefail
clangxx=$1 src=$2 work=$3 target=$4 seconds=$5
mkdir -p "$work/corpus-$target" "$work/obj"
binary="$work/fuzz_$target"
flags=(-std=c++20 -O1 -g -ffp-contract=off -fsanitize=fuzzer-no-link,address,undefined
       -I"$src/proto/include" -I"$src/sim/include" -I/usr/include/eigen3
       -DSWARM_SCENARIO_DIR="\"$src/sim/scenarios\"")
# proto and sim are compiled once for both targets (the other fuzz test waits on the lock), each
# file again only when it or a header changed, two at a time.
exec 9>"$work/build.lock"
flock 9
newest_header=$(ls -t "$src"/proto/include/proto/*.hpp "$src"/sim/include/sim/*.hpp | head -1)
stale=()
objects=()
for source in "$src"/proto/src/*.cpp "$src"/sim/src/*.cpp; do
  module=$(basename "$(dirname "$(dirname "$source")")")
  object="$work/obj/${module}_$(basename "$source" .cpp).o"
  objects+=("$object")
  if [ ! -f "$object" ] || [ "$source" -nt "$object" ] || [ "$newest_header" -nt "$object" ]; then
    stale+=("$source:$object")
  fi
done
if [ ${#stale[@]} -gt 0 ]; then
  echo "compiling ${#stale[@]} proto/sim source(s) for the fuzz targets"
  printf '%s\n' "${stale[@]}" | xargs -P "$(nproc)" -I{} sh -c \
    'src_obj="{}"; exec "$0" "$@" -c "${src_obj%%:*}" -o "${src_obj#*:}"' "$clangxx" "${flags[@]}"
fi
target_source="$src/tests/fuzz/fuzz_$target.cpp"
if [ ! -x "$binary" ] || [ "$target_source" -nt "$binary" ] || [ -n "$(find "$work/obj" -newer "$binary" -name '*.o')" ]; then
  echo "linking $binary"
  "$clangxx" "${flags[@]}" -fsanitize=fuzzer "$target_source" "${objects[@]}" -o "$binary"
fi
flock -u 9
if [ "$target" = messages ]; then
  python3 - "$src/proto/vectors/messages.json" "$work/corpus-$target" <<'PY'
import json, sys, hashlib
seeds = [m["text"].encode() for m in json.load(open(sys.argv[1]))]
# Foxglove client messages (PROTOCOL.md "Foxglove"), text and binary.
seeds += [b'{"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]}',
          b'{"op":"unsubscribe","subscriptionIds":[1]}',
          b'{"op":"advertise","channels":[{"id":1,"topic":"/swarm/command","encoding":"json","schemaName":"m"}]}',
          b'{"op":"unadvertise","channelIds":[1]}',
          b'\x01\x01\x00\x00\x00{"d_angle_deg":4.5,"d_speed":0.01}',
          b'{"d_angle_deg":-3,"d_zones":0.02}']
for text in seeds:
    open(f"{sys.argv[2]}/{hashlib.sha1(text).hexdigest()}", "wb").write(text)
PY
else
  cp "$src"/proto/vectors/frame_*.bin "$work/corpus-$target/"
fi
"$binary" -max_total_time="$seconds" -max_len=8192 -print_final_stats=1 "$work/corpus-$target" 2>&1 | tail -15
