find_package(benchmark REQUIRED)
pkg_check_modules(FUZZYLITE_BENCH REQUIRED IMPORTED_TARGET fuzzylite)

# The fuzzylite baseline: the oracle's bridge (tests/oracle), compiled once for both programs.
add_library(flcgen_bench_fuzzylite STATIC ${PROJECT_SOURCE_DIR}/tests/oracle/fuzzylite_bridge.cpp)
target_include_directories(flcgen_bench_fuzzylite PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(flcgen_bench_fuzzylite PUBLIC flcgen_core PkgConfig::FUZZYLITE_BENCH)
flcgen_strict_warnings(flcgen_bench_fuzzylite)

# flcgen_add_bench(NAME): one Google Benchmark program, bench/NAME.cpp. Specs are read from the
# source tree, so the programs run from any folder.
function(flcgen_add_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE flcgen_core flcgen_bench_fuzzylite benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE FLCGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  flcgen_strict_warnings(${name})
endfunction()

flcgen_add_bench(engine_bench)
flcgen_add_bench(simulator_bench)
flcgen_add_bench(plant_bench)
