# A host project that uses flcgen_add_controller like a firmware would, built with the host's C
# compiler: flc_host_check runs nv_flc_step and compares it with numbers taken from
# `flcgen generate --dump-resolved` (tests/firmware/CMakeLists.txt builds and runs it).
cmake_minimum_required(VERSION 3.25)
project(flcgen_host_check LANGUAGES C)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_LIST_DIR}/../../../cmake")
include(FlcgenController)

set(FLC_SPEC "../../../specs/nguyen_vu_2021.yaml" CACHE STRING
    "Controller spec with prefix nv and inputs (heading_error, velocity); relative to this folder")

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
add_compile_options(-Wall -Wextra -Wconversion -Wsign-conversion -Wcast-qual -Wshadow -Wstrict-prototypes
                    -Wmissing-prototypes -pedantic)

# An existing executable, extended with the generated nv_flc.c.
add_executable(flc_host_check flc_host_check.c)
flcgen_add_controller(flc_host_check "${FLC_SPEC}" OUTPUT_DIR generated)

# The expected numbers: knots, table and kinematics of the resolved model. The spec is a
# configure dependency (flcgen_add_controller), so they follow every edit of it.
execute_process(COMMAND "${FLCGEN_EXECUTABLE}" generate "${FLC_SPEC}" --dump-resolved
                WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" OUTPUT_VARIABLE resolved
                RESULT_VARIABLE result COMMAND_ERROR_IS_FATAL ANY)
function(json_array_to_c json out)
  string(JSON count LENGTH "${json}")
  math(EXPR last "${count} - 1")
  set(items "")
  foreach(i RANGE ${last})
    string(JSON item GET "${json}" ${i})
    list(APPEND items "${item}")
  endforeach()
  string(REPLACE ";" ", " items "${items}")
  set(${out} "${items}" PARENT_SCOPE)
endfunction()
string(JSON heading_name GET "${resolved}" inputs 0 name)
string(JSON velocity_name GET "${resolved}" inputs 1 name)
if(NOT heading_name STREQUAL "heading_error" OR NOT velocity_name STREQUAL "velocity")
  message(FATAL_ERROR "${FLC_SPEC}: expected inputs (heading_error, velocity), got (${heading_name}, ${velocity_name})")
endif()
string(JSON heading_knots_json GET "${resolved}" inputs 0 knots)
string(JSON velocity_knots_json GET "${resolved}" inputs 1 knots)
string(JSON table_json GET "${resolved}" table)
json_array_to_c("${heading_knots_json}" EXPECTED_HEADING_KNOTS)
json_array_to_c("${velocity_knots_json}" EXPECTED_VELOCITY_KNOTS)
json_array_to_c("${table_json}" EXPECTED_TABLE)
string(JSON EXPECTED_TOLERANCE_LSB GET "${resolved}" tolerance_lsb)
foreach(key velocity_gain omega_gain gain_shift wheel_limit_code)
  string(TOUPPER "${key}" upper)
  string(JSON EXPECTED_${upper} GET "${resolved}" kinematics ${key})
endforeach()
get_filename_component(spec_path "${FLC_SPEC}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
file(READ "${spec_path}" spec_text)
if(NOT spec_text MATCHES "\n[ \t]+wheel_radius_m:[ \t]*([0-9.]+)")
  message(FATAL_ERROR "${FLC_SPEC}: no robot.wheel_radius_m")
endif()
set(EXPECTED_WHEEL_RADIUS_M "${CMAKE_MATCH_1}")
file(CONFIGURE OUTPUT expected_values.h CONTENT [[
/* Written by tests/firmware/host_project/CMakeLists.txt from `flcgen generate @FLC_SPEC@ --dump-resolved`. */
static const int16_t expected_heading_knots[] = {@EXPECTED_HEADING_KNOTS@};
static const int16_t expected_velocity_knots[] = {@EXPECTED_VELOCITY_KNOTS@};
/* omega at every knot pair, row-major, heading_error varies slowest */
static const int16_t expected_table[] = {@EXPECTED_TABLE@};
#define EXPECTED_VELOCITY_GAIN @EXPECTED_VELOCITY_GAIN@
#define EXPECTED_OMEGA_GAIN @EXPECTED_OMEGA_GAIN@
#define EXPECTED_GAIN_SHIFT @EXPECTED_GAIN_SHIFT@
#define EXPECTED_WHEEL_LIMIT_CODE @EXPECTED_WHEEL_LIMIT_CODE@
#define EXPECTED_WHEEL_RADIUS_M @EXPECTED_WHEEL_RADIUS_M@
#define EXPECTED_TOLERANCE_LSB @EXPECTED_TOLERANCE_LSB@
]] @ONLY)
target_include_directories(flc_host_check PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
