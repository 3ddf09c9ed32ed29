# STM32F407 firmware sketch around a generated controller. From the repository root:
#   cmake -S examples/stm32f407 -B build-stm32f407 -DFLCGEN_EXECUTABLE=$PWD/build/flcgen
#   cmake --build build-stm32f407
# Tuned spec: -DFLC_SPEC=/path/to/tuned.yaml (its prefix must stay nv, as main.c calls nv_flc_step).
cmake_minimum_required(VERSION 3.25)

# The toolchain must be chosen before project(); default to the repository's.
if(NOT CMAKE_TOOLCHAIN_FILE)
  set(CMAKE_TOOLCHAIN_FILE "${CMAKE_CURRENT_LIST_DIR}/../../cmake/arm-none-eabi.cmake" CACHE FILEPATH "CMake toolchain file")
endif()
project(stm32f407_flc_example LANGUAGES C)
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Generic" OR NOT CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
  message(FATAL_ERROR "this example cross-compiles: configure it with -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_LIST_DIR}/../../cmake")
include(FlcgenController)

set(FLC_SPEC "../../specs/nguyen_vu_2021.yaml" CACHE STRING
    "Controller spec, e.g. a tuned one from flcgen tune; a relative path is taken from this folder")

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE MinSizeRel CACHE STRING "Build type" FORCE)
endif()
# -Werror comes from -DCMAKE_COMPILE_WARNING_AS_ERROR=ON (the tests set it).
add_compile_options(-Wall -Wextra -Wconversion -Wsign-conversion -Wcast-qual -Wshadow -Wstrict-prototypes
                    -Wmissing-prototypes -pedantic)

# The controller: a static library of the generated nv_flc.c, with nv_flc.h on its include path.
flcgen_add_controller(flc_controller "${FLC_SPEC}")

# TIM6's period comes from the spec's control_period_s, a plain decimal number of seconds,
# turned into whole microseconds here (the generated header does not carry it).
get_filename_component(spec_path "${FLC_SPEC}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
file(STRINGS "${spec_path}" period_lines REGEX "^control_period_s:")
if(NOT period_lines MATCHES "^control_period_s:[ \t]*([0-9]*)\\.?([0-9]*)[ \t]*(#.*)?$")
  message(FATAL_ERROR "${FLC_SPEC}: this example needs a top-level 'control_period_s: <seconds>' written as a "
                      "plain decimal (got '${period_lines}')")
endif()
set(period_whole "${CMAKE_MATCH_1}")
string(SUBSTRING "${CMAKE_MATCH_2}000000" 0 6 period_micro)
string(SUBSTRING "${CMAKE_MATCH_2}000000" 6 -1 period_rest)
if(NOT period_rest MATCHES "^0*$")
  message(FATAL_ERROR "${FLC_SPEC}: control_period_s must be a whole number of microseconds")
endif()
if(period_whole STREQUAL "")
  set(period_whole 0)
endif()
# A leading 1 keeps math() from meeting a number that starts with 0.
math(EXPR FLC_CONTROL_PERIOD_US "${period_whole} * 1000000 + 1${period_micro} - 1000000")
message(STATUS "Control period: ${FLC_CONTROL_PERIOD_US} us (${FLC_SPEC})")

add_executable(stm32f407_flc_example main.c board_stubs.c startup_stm32f407xx.c)
target_compile_definitions(stm32f407_flc_example PRIVATE FLC_CONTROL_PERIOD_US=${FLC_CONTROL_PERIOD_US})
target_link_libraries(stm32f407_flc_example PRIVATE flc_controller)
set(linker_script "${CMAKE_CURRENT_SOURCE_DIR}/STM32F407VE_FLASH.ld")
target_link_options(stm32f407_flc_example PRIVATE
  "-T${linker_script}" -nostartfiles --specs=nano.specs --specs=nosys.specs
  "-Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/stm32f407_flc_example.map" -Wl,--print-memory-usage)
set_target_properties(stm32f407_flc_example PROPERTIES LINK_DEPENDS "${linker_script}")
add_custom_command(TARGET stm32f407_flc_example POST_BUILD
  COMMAND "${CMAKE_OBJCOPY}" -O ihex "$<TARGET_FILE:stm32f407_flc_example>" "${CMAKE_CURRENT_BINARY_DIR}/stm32f407_flc_example.hex"
  COMMAND "${CMAKE_OBJCOPY}" -O binary "$<TARGET_FILE:stm32f407_flc_example>" "${CMAKE_CURRENT_BINARY_DIR}/stm32f407_flc_example.bin"
  COMMENT "stm32f407_flc_example.hex and .bin (flash at 0x08000000)"
  VERBATIM)
