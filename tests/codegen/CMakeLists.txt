flcgen_add_test(codegen_test SOURCES codegen_test.cpp input_count_test.cpp)
