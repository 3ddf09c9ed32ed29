#!/usr/bin/env bash
# Builds flcgen and its tests with clang, AddressSanitizer and UndefinedBehaviorSanitizer into
# build-sanitize/ (scripts/sanitized_tree.sh) and runs the CTest suite there, without the long
# runs labelled `exhaustive` (scripts/test.sh runs those, unsanitized).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitized_tree.sh
configure_sanitized_tree
cmake --build "$sanitized_build_dir" -j"$(nproc)"
ctest --test-dir "$sanitized_build_dir" --output-on-failure -j"$(nproc)" -LE exhaustive
