# The Verilog backend: Verilator, Icarus Verilog and yosys must be on PATH (scripts/setup.sh).
flcgen_add_test(fpga_test SOURCES fpga_test.cpp)
