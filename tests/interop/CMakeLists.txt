# Import and export of .fis, .fll and .fcl (generator/interop): round trips, fuzzylite reading
# the exports, the error corpus, the import/export commands, and the controllers fuzzylite ships.
flcgen_add_test(interop_roundtrip_test SOURCES interop_roundtrip_test.cpp)
flcgen_add_test(interop_fuzzylite_test SOURCES interop_fuzzylite_test.cpp LIBS PkgConfig::FUZZYLITE)
flcgen_add_test(interop_errors_test SOURCES interop_errors_test.cpp)
flcgen_add_test(interop_cli_test SOURCES interop_cli_test.cpp)
flcgen_add_test(examples_test SOURCES examples_test.cpp LIBS PkgConfig::FUZZYLITE)
