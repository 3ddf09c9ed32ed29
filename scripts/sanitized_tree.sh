# Sourced by scripts/sanitize.sh and scripts/fuzz.sh: configures the one sanitized tree both use,
# clang-14 with ASan and UBSan (float-to-integer overflow included, every report fatal) and
# libFuzzer's coverage instrumentation (FLCGEN_FUZZ, cmake/FlcgenSanitizers.cmake), so CI compiles
# the sanitized library once for the tests and the fuzz targets. The instrumentation costs the
# tests some speed and changes nothing else. Why clang rather than GCC 12: docs/testing.md.
sanitized_build_dir=${FLCGEN_SANITIZE_BUILD_DIR:-build-sanitize}

configure_sanitized_tree() {
  local launcher=()
  if command -v ccache > /dev/null; then
    launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
  cmake -S . -B "$sanitized_build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 \
    -DCMAKE_CXX_COMPILER=clang++-14 -DFLCGEN_FUZZ=ON -DFLCGEN_BUILD_BENCH=OFF "${launcher[@]}" \
    > "$sanitized_build_dir.configure.log" 2>&1 || { cat "$sanitized_build_dir.configure.log"; return 1; }
  rm -f "$sanitized_build_dir.configure.log"
}

# Every sanitizer report aborts (the flags already make it fatal; abort_on_error gives a core and
# a non-zero status in every case), and leaks count.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
