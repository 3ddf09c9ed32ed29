flcgen_add_test(cli_test SOURCES cli_test.cpp)
flcgen_add_test(hardening_cli_test SOURCES hardening_cli_test.cpp)
flcgen_add_test(loop_cli_test SOURCES loop_cli_test.cpp)
