winglbm_test(test_lattice_d3q15 SOURCES test_d3q15.cpp PROCESSES 1 LABELS unit)
