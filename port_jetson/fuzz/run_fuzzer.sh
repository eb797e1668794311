#!/usr/bin/env bash
# run_fuzzer.sh build BUILD_DIR          configure and build the fuzz targets with clang-14
# run_fuzzer.sh run BUILD_DIR NAME SECONDS   run one for SECONDS, printing libFuzzer's summary
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
mode=$1 dir=$2
case "$mode" in
  build)
    cmake -S "$here" -B "$dir" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Debug >/dev/null
    cmake --build "$dir" -j2 >/dev/null
    echo "fuzz targets built in $dir" ;;
  run)
    name=$3 seconds=$4
    corpus="$dir/corpus-$name"
    mkdir -p "$corpus"
    # Seeds: a PCMD datagram and a drone's discovery reply, as in BEBOP_PROTOCOL.md.
    printf '\x02\x0a\x00\x14\x00\x00\x00\x01\x00\x02\x00\x01\x00\x00\x00\x00\x00\x00\x00\x00' >"$corpus/seed-pcmd"
    printf '{"status":0,"c2d_port":54321,"arstream_fragment_size":65000}\0' >"$corpus/seed-reply"
    "$dir/$name" -max_total_time="$seconds" -print_final_stats=1 -rss_limit_mb=1024 \
      -artifact_prefix="$dir/crash-$name-" "$corpus" 2>&1 | grep -E '^(stat::number_of_executed_units|stat::peak_rss_mb|Done|==[0-9]+==ERROR|SUMMARY)' || true
    # libFuzzer exits non-zero on a finding; pipefail would hide that behind grep, so check again.
    ! ls "$dir"/crash-"$name"-* >/dev/null 2>&1 ;;
  *) echo "run_fuzzer.sh: unknown mode '$mode'" >&2; exit 2 ;;
esac
