# Fields and boxes (include/winglbm/grid/): no MPI in them, one rank.
winglbm_test(test_grid SOURCES test_field.cpp test_box.cpp PROCESSES 1 LABELS unit)
