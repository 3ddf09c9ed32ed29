# MISRA C:2012 with cppcheck 2.10's addon over the generated C (every spec that generates, its
# float baseline, the committed firmware) and the STM32F407 example, against the deviation record
# of docs/misra.md. misra_audit runs the same audit on any other sources.
find_program(FLCGEN_CPPCHECK cppcheck REQUIRED)
find_file(FLCGEN_MISRA_ADDON misra.py PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cppcheck/addons
          /usr/share/cppcheck/addons NO_DEFAULT_PATH REQUIRED DOC "cppcheck's MISRA addon")

add_library(misra_audit_core STATIC misra_audit.cpp)
target_link_libraries(misra_audit_core PUBLIC flcgen_core)
target_include_directories(misra_audit_core PUBLIC ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/generator)
flcgen_strict_warnings(misra_audit_core)

add_executable(misra_audit misra_audit_main.cpp)
target_link_libraries(misra_audit PRIVATE misra_audit_core)
flcgen_strict_warnings(misra_audit)

flcgen_add_test(misra_test SOURCES misra_test.cpp LIBS misra_audit_core)
target_compile_definitions(misra_test PRIVATE FLCGEN_MISRA_ADDON="${FLCGEN_MISRA_ADDON}")

# The command as a user would run it on a folder of generated C: the committed firmware.
add_test(NAME misra_audit_committed_firmware
         COMMAND misra_audit --generated generated/nguyen_vu_2021/nv_flc.c
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(misra_audit_committed_firmware PROPERTIES
                     PASS_REGULAR_EXPRESSION "15 findings: 0 mandatory, 0 required, 13 advisory, 2 cppcheck; 0 not in")
