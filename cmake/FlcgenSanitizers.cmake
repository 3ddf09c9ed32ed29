# Sanitized builds, for the whole tree (the library, the tool, the tests and the fuzz targets):
#   FLCGEN_SANITIZE=ON  AddressSanitizer and UndefinedBehaviorSanitizer, float-to-integer overflow
#                       included (it is not part of -fsanitize=undefined), every report fatal, so a
#                       test or a fuzz run that trips one fails instead of printing and going on.
#   FLCGEN_FUZZ=ON      the same plus libFuzzer's coverage instrumentation, and the targets in
#                       fuzz/. scripts/sanitized_tree.sh configures both, with clang-14.
# Included before any target is defined, so the flags reach every translation unit.
option(FLCGEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLCGEN_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies FLCGEN_SANITIZE)" OFF)

if((FLCGEN_SANITIZE OR FLCGEN_FUZZ) AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 under -fsanitize reports -Wmaybe-uninitialized inside <regex> (std::function in its
  # automaton) in every translation unit that uses it, false positives that -Werror turns into a
  # failed build; clang builds the same code warning-free, and libFuzzer needs clang anyway.
  message(FATAL_ERROR "FLCGEN_SANITIZE and FLCGEN_FUZZ build with clang: configure with "
                      "-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14, as scripts/sanitize.sh does "
                      "(docs/testing.md says why not GCC 12)")
endif()

if(FLCGEN_SANITIZE OR FLCGEN_FUZZ)
  set(FLCGEN_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
                             -fno-omit-frame-pointer)
  add_compile_options(${FLCGEN_SANITIZER_FLAGS})
  add_link_options(${FLCGEN_SANITIZER_FLAGS})
endif()

if(FLCGEN_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
