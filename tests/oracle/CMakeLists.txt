# flcgen::Engine against fuzzylite 6 on the paper's spec and specs/examples/.
flcgen_add_test(oracle_test SOURCES oracle_test.cpp fuzzylite_bridge.cpp LIBS PkgConfig::FUZZYLITE)
# flcgen against fuzzylite 6 and Octave's fuzzy-logic-toolkit on specs/interop/ in .fis, .fll and .fcl.
flcgen_add_test(parity_test SOURCES parity_test.cpp octave_runner.cpp LIBS PkgConfig::FUZZYLITE)
# flcgen against the toolkit on the .fis files the toolkit ships.
flcgen_add_test(octave_examples_test SOURCES octave_examples_test.cpp octave_runner.cpp)
