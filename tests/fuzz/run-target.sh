#!/usr/bin/env bash
# Runs one libFuzzer target for SECONDS on a scratch copy of its seed corpus
# (the seeds in tests/fuzz are never written to) and prints one summary line:
#   fuzz_<input>: runs N, execs/s N, corpus N, result ok | FINDING (artifact: PATH)
# A finding's input (crash-*, leak-*, timeout-*, oom-*) is kept in ARTIFACTS.
# Exit status: 0 without a finding, 1 with one (or when the target could not run).
# Usage: run-target.sh FUZZER SEEDS WORKDIR SECONDS ARTIFACTS
set -uo pipefail
[ $# -eq 5 ] || { echo "usage: $0 FUZZER SEEDS WORKDIR SECONDS ARTIFACTS" >&2; exit 1; }
fuzzer=$1 seeds=$2 work=$3 seconds=$4 artifacts=$5
name=$(basename "$fuzzer")

rm -rf "$work"
mkdir -p "$work/corpus" "$artifacts"
if [ -d "$seeds" ]; then cp -R "$seeds"/. "$work/corpus"/; fi
log=$work/fuzz.log
dict=()  # tests/fuzz/<input>.dict: the format's words, so mutations find tags and keys sooner
[ -f "$seeds.dict" ] && dict=(-dict="$seeds.dict")
# -timeout: an input that takes longer is a hang (a finding); -rss_limit_mb:
# so is one that needs more memory. -max_len: scripts and files up to 64 KiB.
"$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 "${dict[@]}" \
  -artifact_prefix="$artifacts/" "$work/corpus" >"$log" 2>&1
rc=$?

stat() { sed -n "s/^stat::$1: *\([0-9]*\).*/\1/p" "$log" | tail -n 1; }
runs=$(stat number_of_executed_units)
rate=$(stat average_exec_per_sec)
corpus=$(find "$work/corpus" -type f | wc -l)
artifact=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)
if [ "$rc" -eq 0 ] && [ -n "$runs" ]; then
  echo "$name: runs ${runs}, execs/s ${rate:-?}, corpus ${corpus}, result ok"
  exit 0
fi
echo "$name: runs ${runs:-?}, execs/s ${rate:-?}, corpus ${corpus}, result FINDING (exit $rc${artifact:+, artifact: $artifact}; log: $log)"
grep -m 3 -E 'ERROR: |runtime error|SUMMARY' "$log" | sed 's/^/    /'
exit 1
