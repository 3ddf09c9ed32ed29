# Firmware integration: the STM32F407 example cross-compiled with cmake/arm-none-eabi.cmake, a
# host project built with flcgen_add_controller, and regeneration when the spec or flcgen
# changes. Each nested project gets a fresh configuration (--fresh) in this binary folder with
# the generator of the main build; -Werror comes from CMAKE_COMPILE_WARNING_AS_ERROR, the other
# warnings (-Wall -Wextra -Wconversion -Wsign-conversion -Wcast-qual -Wshadow, prototypes,
# -pedantic, C99) from the projects themselves.
set(example_build "${CMAKE_CURRENT_BINARY_DIR}/stm32f407")
set(host_build "${CMAKE_CURRENT_BINARY_DIR}/host")
set(nested_args -G "${CMAKE_GENERATOR}" "-DCMAKE_MAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
    "-DFLCGEN_EXECUTABLE=$<TARGET_FILE:flcgen>" -DCMAKE_COMPILE_WARNING_AS_ERROR=ON)

# (a) The example, cross-compiled.
add_test(NAME firmware_example_configure
         COMMAND "${CMAKE_COMMAND}" --fresh -S "${PROJECT_SOURCE_DIR}/examples/stm32f407" -B "${example_build}"
                 "-DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/arm-none-eabi.cmake"
                 -DCMAKE_EXPORT_COMPILE_COMMANDS=ON ${nested_args})
add_test(NAME firmware_example_build COMMAND "${CMAKE_COMMAND}" --build "${example_build}")
# (b) What the ELF and the controller object hold.
add_test(NAME firmware_elf_symbols
         COMMAND "${CMAKE_COMMAND}" -DCHECK=symbols "-DBUILD_DIR=${example_build}"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/check_firmware.cmake")
add_test(NAME firmware_controller_integer_only
         COMMAND "${CMAKE_COMMAND}" -DCHECK=integer_only "-DBUILD_DIR=${example_build}"
                 "-DPROBE=${CMAKE_CURRENT_SOURCE_DIR}/vfp_probe.c" -P "${CMAKE_CURRENT_SOURCE_DIR}/check_firmware.cmake")
set_tests_properties(firmware_example_configure PROPERTIES FIXTURES_SETUP firmware_configured)
set_tests_properties(firmware_example_build PROPERTIES FIXTURES_REQUIRED firmware_configured
                     FIXTURES_SETUP firmware_built)
set_tests_properties(firmware_elf_symbols firmware_controller_integer_only PROPERTIES
                     FIXTURES_REQUIRED firmware_built)
find_program(FLCGEN_ARM_NONE_EABI_GCC arm-none-eabi-gcc DOC "Cross compiler for the firmware tests")
if(NOT FLCGEN_ARM_NONE_EABI_GCC)
  message(STATUS "arm-none-eabi-gcc not found: the cross-compiled firmware tests are disabled")
  set_tests_properties(firmware_example_configure firmware_example_build firmware_elf_symbols
                       firmware_controller_integer_only PROPERTIES DISABLED TRUE)
endif()

# (c) A host project: flcgen_add_controller with the host's C compiler; its program checks
# nv_flc_step against the resolved model (flcgen generate --dump-resolved).
add_test(NAME firmware_host_configure
         COMMAND "${CMAKE_COMMAND}" --fresh -S "${CMAKE_CURRENT_SOURCE_DIR}/host_project" -B "${host_build}"
                 "-DCMAKE_C_COMPILER=${CMAKE_C_COMPILER}" ${nested_args})
add_test(NAME firmware_host_build COMMAND "${CMAKE_COMMAND}" --build "${host_build}")
# Through cmake -E chdir: the program does not exist until firmware_host_build has run.
add_test(NAME firmware_host_step COMMAND "${CMAKE_COMMAND}" -E chdir "${host_build}" "${host_build}/flc_host_check")
set_tests_properties(firmware_host_configure PROPERTIES FIXTURES_SETUP firmware_host_configured)
set_tests_properties(firmware_host_build PROPERTIES FIXTURES_REQUIRED firmware_host_configured
                     FIXTURES_SETUP firmware_host_built)
set_tests_properties(firmware_host_step PROPERTIES FIXTURES_REQUIRED firmware_host_built
                     PASS_REGULAR_EXPRESSION "all [0-9]+ checks passed" FAIL_REGULAR_EXPRESSION "FAIL")

# (c') The same host project with Clang, so the controller and the sketch's flags are held on both
# compilers (the main build's compiler is GCC on Debian).
find_program(FLCGEN_CLANG clang DOC "Clang, for the host project's second build")
set(host_clang_build "${CMAKE_CURRENT_BINARY_DIR}/host_clang")
add_test(NAME firmware_host_clang_configure
         COMMAND "${CMAKE_COMMAND}" --fresh -S "${CMAKE_CURRENT_SOURCE_DIR}/host_project" -B "${host_clang_build}"
                 "-DCMAKE_C_COMPILER=${FLCGEN_CLANG}" ${nested_args})
add_test(NAME firmware_host_clang_build COMMAND "${CMAKE_COMMAND}" --build "${host_clang_build}")
add_test(NAME firmware_host_clang_step COMMAND "${CMAKE_COMMAND}" -E chdir "${host_clang_build}" "${host_clang_build}/flc_host_check")
set_tests_properties(firmware_host_clang_configure PROPERTIES FIXTURES_SETUP firmware_host_clang_configured)
set_tests_properties(firmware_host_clang_build PROPERTIES FIXTURES_REQUIRED firmware_host_clang_configured
                     FIXTURES_SETUP firmware_host_clang_built TIMEOUT 300)
set_tests_properties(firmware_host_clang_step PROPERTIES FIXTURES_REQUIRED firmware_host_clang_built
                     PASS_REGULAR_EXPRESSION "all [0-9]+ checks passed" FAIL_REGULAR_EXPRESSION "FAIL")
if(NOT FLCGEN_CLANG)
  message(STATUS "clang not found: the host project's Clang build is disabled")
  set_tests_properties(firmware_host_clang_configure firmware_host_clang_build firmware_host_clang_step
                       PROPERTIES DISABLED TRUE)
endif()

# (d) Regeneration on a copy of the spec and of flcgen.
add_test(NAME firmware_regeneration
         COMMAND "${CMAKE_COMMAND}" "-DHOST_PROJECT=${CMAKE_CURRENT_SOURCE_DIR}/host_project"
                 "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/regeneration" "-DSPEC=${PROJECT_SOURCE_DIR}/specs/nguyen_vu_2021.yaml"
                 "-DFLCGEN=$<TARGET_FILE:flcgen>" "-DGENERATOR=${CMAKE_GENERATOR}" "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
                 "-DC_COMPILER=${CMAKE_C_COMPILER}" -P "${CMAKE_CURRENT_SOURCE_DIR}/regenerate.cmake")
set_tests_properties(firmware_example_build firmware_host_build firmware_regeneration PROPERTIES TIMEOUT 300)
