#!/bin/sh
# Runs each libFuzzer target for SECONDS (default 600), one at a time, starting from the committed
# corpus, and prints one line per target: executions, seconds, corpus size, findings.
# Needs the clang fuzz build:  cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ \
#   -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRIDSHADOW_FUZZ=ON && ninja -C build-fuzz gridshadow_fuzz_targets
# Usage: [FUZZ_TIMEOUT=S] tools/fuzz_campaign.sh [SECONDS] [OUTDIR] [TARGET...]   (S: seconds an input may take, default 20)
set -eu
cd "$(dirname "$0")/.."
secs=${1:-600}
out=${2:-out/fuzz}
shift 2 2>/dev/null || true
targets=${*:-"obj off ply stl gsg gltf"}
mkdir -p "$out"
echo "target,seconds,executions,exec_per_s,corpus_files,findings"
for t in $targets; do
  work="$out/corpus_$t"; mkdir -p "$work" "$out/artifacts_$t"
  cp -n tests/fuzz/corpus/$t/* "$work/" 2>/dev/null || true
  start=$(date +%s)
  set +e
  ASAN_OPTIONS=detect_leaks=1 nice -n 10 build-fuzz/tests/fuzz/gridshadow_fuzz_$t \
    -max_total_time="$secs" -timeout="${FUZZ_TIMEOUT:-20}" -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$out/artifacts_$t/" "$work" >"$out/$t.log" 2>&1
  rc=$?
  set -e
  end=$(date +%s)
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$out/$t.log" | grep -o '[0-9]*$' || echo 0)
  findings=$(ls "$out/artifacts_$t" | wc -l)
  files=$(ls "$work" | wc -l)
  el=$((end - start))
  echo "$t,$el,$execs,$((execs / (el > 0 ? el : 1))),$files,$findings (rc $rc)"
done
