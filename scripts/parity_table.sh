#!/usr/bin/env bash
# Builds tests/oracle/parity_test (Release) and prints the parity table of issue 5 as Markdown:
# each controller of specs/interop/ (and the paper's spec) in each format, the points compared and
# the largest difference against fuzzylite 6 and against Octave's fuzzy-logic-toolkit, with the
# bound each Octave comparison is held to (docs/interop.md#parity-with-fuzzylite-and-octave),
# then the measured disagreements between the two oracles. Octave takes about a minute.
#
# Usage: scripts/parity_table.sh [BUILD_DIR]     (default: build-parity in the source tree)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build-parity}"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)" --target parity_test >/dev/null
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
status=0
(cd "$root" && "$build/tests/oracle/parity_test" --gtest_filter='Oracles/Parity.*:OracleDisagreements.*:ParityControllers.*') >"$log" 2>&1 ||
  status=$?

echo "Commands: cmake -S . -B build-parity -DCMAKE_BUILD_TYPE=Release && cmake --build build-parity -j2"
echo "          build-parity/tests/oracle/parity_test   (or: ctest --test-dir build-parity -R 'Parity|OracleDisagreements' -j2)"
echo
sed -n '/^Parity table/,/^\[==========\]/p' "$log" | sed '1d;$d'
echo "Oracle disagreements (OracleDisagreements.AreMeasured):"
echo
grep -E '^\([a-f]\) |^Octave: .*probe' "$log" | sed 's/^/    /'
grep -E '^Octave: [0-9]+ jobs' "$log" | awk '{ s += $5 } END { printf "\nOctave time: %.1f s over %d octave-cli runs\n", s, NR }'
if [ "$status" -ne 0 ]; then
  echo
  echo "parity_test FAILED (exit $status):"
  grep -E 'Failure|Expected|FAILED|refused|cannot export' "$log" | head -40
fi
exit "$status"
