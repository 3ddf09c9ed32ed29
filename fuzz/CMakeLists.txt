# libFuzzer targets, one per reader (and one round trip per interop format). Configured only with
# FLCGEN_FUZZ=ON (cmake/FlcgenSanitizers.cmake), which instruments flcgen_core for coverage and
# builds it with ASan and UBSan; scripts/fuzz.sh configures build-fuzz/ and runs them.

# flcgen_add_fuzzer(NAME [SOURCES...]): NAME.cpp plus SOURCES, linked with libFuzzer's main.
function(flcgen_add_fuzzer name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE flcgen_core)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/generator ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE FLCGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  flcgen_strict_warnings(${name})
  add_dependencies(fuzzers ${name})
endfunction()

add_custom_target(fuzzers)
flcgen_add_fuzzer(fuzz_spec)
flcgen_add_fuzzer(fuzz_scenario)
flcgen_add_fuzzer(fuzz_import_fis)
flcgen_add_fuzzer(fuzz_import_fll)
flcgen_add_fuzzer(fuzz_import_fcl)
flcgen_add_fuzzer(fuzz_roundtrip_fis)
flcgen_add_fuzzer(fuzz_roundtrip_fll)
flcgen_add_fuzzer(fuzz_roundtrip_fcl)
# read_points_text lives with the eval command, outside flcgen_core.
flcgen_add_fuzzer(fuzz_points_csv ${PROJECT_SOURCE_DIR}/generator/cli/eval_command.cpp
                  ${PROJECT_SOURCE_DIR}/generator/cli/limits.cpp)
