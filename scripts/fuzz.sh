#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan into build-sanitize/ (the tree
# scripts/sanitize.sh tests, scripts/sanitized_tree.sh), then runs each chosen target for SECONDS
# and prints executions, exec/s and coverage per target.
#
#   scripts/fuzz.sh TARGET|all SECONDS [libFuzzer flags...]
#   scripts/fuzz.sh all 25                     # the CI smoke
#   scripts/fuzz.sh spec 1800 -runs=1000000    # a long run: 10^6 executions or 30 minutes
#
# TARGET is one of the names below, with or without the fuzz_ prefix. Seeds come from the source
# tree (specs/, the error corpora, tests/interop) and fuzzylite's shipped examples; each target
# also replays its reproducers in fuzz/regressions/<target>/. New inputs accumulate in
# build-sanitize/corpus/<target>/, findings go to build-sanitize/artifacts/<target>/ and the full log to
# build-sanitize/logs/<target>.log. Exit status 1 when any target finds a crash, a sanitizer report, a
# leak, an input slower than 10 s (-timeout=10) or one over the memory limit.
set -euo pipefail
cd "$(dirname "$0")/.."

all_targets=(spec scenario import_fis import_fll import_fcl roundtrip_fis roundtrip_fll roundtrip_fcl points_csv)
usage() {
  echo "usage: scripts/fuzz.sh TARGET|all SECONDS [libFuzzer flags...]" >&2
  echo "targets: ${all_targets[*]}" >&2
  exit 2
}
[ $# -ge 2 ] || usage
choice=${1#fuzz_}
seconds=$2
shift 2
[[ $seconds =~ ^[1-9][0-9]*$ ]] || usage
if [ "$choice" = all ]; then
  targets=("${all_targets[@]}")
else
  [[ " ${all_targets[*]} " == *" $choice "* ]] || usage
  targets=("$choice")
fi

source scripts/sanitized_tree.sh
build_dir=$sanitized_build_dir
configure_sanitized_tree
cmake --build "$build_dir" -j"$(nproc)" --target "${targets[@]/#/fuzz_}" > "$build_dir.build.log" 2>&1 ||
  { cat "$build_dir.build.log"; exit 1; }
rm -f "$build_dir.build.log"

fuzzylite_examples=/usr/share/doc/fuzzylite/examples  # the Debian package fuzzylite
# The seed files of a target, one per line.
seeds_of() {
  case $1 in
    spec)
      ls specs/*.yaml specs/examples/*.yaml tuning/*.yaml tests/spec_errors/cases/*.yaml tests/fpga/specs/*.yaml \
        tests/data/*.yaml ;;
    scenario) ls specs/scenarios/*.yaml tests/spec_errors/scenarios/*.yaml ;;
    import_*|roundtrip_*)
      local extension=${1#*_}
      find specs tests/interop "$fuzzylite_examples" -name "*.$extension" -type f | sort ;;
    points_csv) ls fuzz/seeds/points_csv/*.csv tests/data/*.csv ;;
  esac
}
dictionary_of() {
  case $1 in
    spec|scenario) echo "fuzz/dictionaries/$1.dict" ;;
    points_csv) echo "fuzz/dictionaries/csv.dict" ;;
    *) echo "fuzz/dictionaries/${1#*_}.dict" ;;
  esac
}

failed=()
summary=()
for target in "${targets[@]}"; do
  seeds=$build_dir/seeds/$target corpus=$build_dir/corpus/$target artifacts=$build_dir/artifacts/$target
  regressions=fuzz/regressions/$target log=$build_dir/logs/$target.log
  rm -rf "$seeds"
  mkdir -p "$seeds" "$corpus" "$artifacts" "$regressions" "$(dirname "$log")"
  seed_count=0
  while IFS= read -r file; do
    cp "$file" "$seeds/$(printf '%03d' "$seed_count")_$(basename "$file")"
    seed_count=$((seed_count + 1))
  done < <(seeds_of "$target")
  echo "fuzz: $target for ${seconds} s ($seed_count seeds, $(ls "$regressions" | wc -l) regressions)"
  status=0
  "$build_dir/fuzz/fuzz_$target" -timeout=10 -max_total_time="$seconds" -print_final_stats=1 \
    -dict="$(dictionary_of "$target")" -artifact_prefix="$artifacts/" "$@" \
    "$corpus" "$seeds" "$regressions" > "$log" 2>&1 || status=$?
  # libFuzzer's status lines: "#N DONE cov: C ft: F corp: ... exec/s: E ...".
  last=$(grep -E '^#[0-9]+[[:space:]]' "$log" | tail -1 || true)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<< "$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<< "$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<< "$last")
  slowest=$(sed -n 's/^stat::slowest_unit_time_sec: *//p' "$log")
  result=ok
  if [ "$status" -ne 0 ]; then
    result="FAILED (exit $status)"
    failed+=("$target")
    grep -E 'ERROR: libFuzzer|ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error|fuzz finding|Test unit written|==ERROR' "$log" | head -20 || true
  fi
  summary+=("$(printf '%-15s %-18s %10s %8s %6s %7s %6s %8s' "$target" "$result" "${runs:-?}" "${rate:-?}" \
    "${cov:-?}" "${ft:-?}" "${corp:-?}" "${slowest:-?}")")
done

echo
printf '%-15s %-18s %10s %8s %6s %7s %6s %8s\n' target result execs exec/s cov ft corpus slowest_s
printf '%s\n' "${summary[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: findings in ${failed[*]}; the inputs are in $build_dir/artifacts/<target>/, the logs in $build_dir/logs/" >&2
  exit 1
fi
