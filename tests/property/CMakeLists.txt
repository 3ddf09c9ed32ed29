# Properties of the float engine, the closed loop and the fixed-point host model over random
# valid specs; PropertyLong is the 3 x 10^4-spec run, labelled exhaustive.
flcgen_add_test(property_test SOURCES property_test.cpp EXHAUSTIVE "PropertyLong.*")
