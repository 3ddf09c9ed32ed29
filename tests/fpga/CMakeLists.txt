# The Verilog backend: Verilator, Icarus Verilog and yosys must be on PATH (scripts/setup.sh).
# Exhaustive (49 to 300 s each under load, scripts/test.sh runs them): the vector runs in
# Verilator and Icarus, and the iCE40 synthesis.
flcgen_add_test(fpga_test SOURCES fpga_test.cpp
                EXHAUSTIVE "VerilogModule.*TenMillionVectors" "Specs/VerilogCases.EqualTheHostModelOnAMillionVectors/*"
                           "VerilogModule.AWrongRoundingIsCaught" "VerilogModule.SynthesizesForTheIce40WithoutLatches")
