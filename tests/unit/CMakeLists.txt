flcgen_add_test(unit_test SOURCES membership_test.cpp engine_test.cpp lint_test.cpp smooth_mamdani_test.cpp
                hardening_test.cpp)
