#!/usr/bin/env bash
# Runs every libFuzzer target of a SWARMNAV_FUZZ build for SECONDS each, starting from the
# committed corpus (copied: the committed files are never changed). A finding leaves its input in
# BUILD/fuzz-artifacts/<name>/ and makes the script exit 1 after all targets ran.
#   scripts/fuzz.sh BUILD [SECONDS] [NAME ...]      (make fuzz: BUILD = build-fuzz, SECONDS = 10)
set -uo pipefail
build=${1:?usage: scripts/fuzz.sh BUILD [SECONDS] [NAME ...]}
seconds=${2:-10}
shift $(($# < 2 ? $# : 2))
src=$(cd "$(dirname "$0")/.." && pwd)
names=("$@")
if [[ ${#names[@]} -eq 0 ]]; then
  for f in "$src"/tests/fuzz/*_fuzz.cpp; do n=$(basename "$f" _fuzz.cpp); names+=("$n"); done
fi
status=0
for n in "${names[@]}"; do
  exe="$build/fuzz/${n}_fuzz"
  if [[ ! -x "$exe" ]]; then echo "fuzz: $exe not built (configure with -DSWARMNAV_FUZZ=ON)"; exit 2; fi
  work="$build/fuzz-corpus/$n" art="$build/fuzz-artifacts/$n"
  mkdir -p "$work" "$art"
  cp -n "$src/tests/fuzz/corpus/$n"/* "$work"/ 2>/dev/null || true
  dict=()
  [[ -f "$src/tests/fuzz/$n.dict" ]] && dict=(-dict="$src/tests/fuzz/$n.dict")
  echo "== $n: ${seconds} s from $(ls "$work" | wc -l) corpus inputs"
  if ! "$exe" "$work" "${dict[@]}" -max_total_time="$seconds" -max_len=16384 -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$art/" -print_final_stats=1 >"$build/fuzz-$n.log" 2>&1; then
    echo "fuzz: $n found a problem; input(s) in $art/, log $build/fuzz-$n.log:"
    grep -E "ERROR|SUMMARY|runtime error|property broken|terminate|deadly" "$build/fuzz-$n.log" | head -5
    status=1
  fi
  grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$build/fuzz-$n.log" | tr '\n' ' '
  echo
done
exit $status
