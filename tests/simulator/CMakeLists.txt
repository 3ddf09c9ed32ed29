flcgen_add_test(simulator_test SOURCES kinematics_test.cpp path_test.cpp closed_loop_test.cpp
                hardening_simulator_test.cpp)
