flcgen_add_test(plants_test SOURCES
  state_space_test.cpp transfer_function_test.cpp ode_test.cpp plant_options_test.cpp differential_drive_test.cpp
  signal_test.cpp metrics_test.cpp pid_test.cpp loop_test.cpp plant_yaml_test.cpp)
# Its own program: it replaces the global operator new to count allocations.
flcgen_add_test(plants_no_heap_test SOURCES no_heap_test.cpp)
# Loop files: the wiring, the shipped fuzzy examples in closed loop, located errors.
flcgen_add_test(plants_loop_test SOURCES loop_file_test.cpp)
