# The no-slip walls (include/winglbm/boundary/): on hand-made nodes and in walled boxes.
winglbm_test(test_boundary_walls SOURCES test_walls.cpp test_walled_box.cpp PROCESSES 1 2 4
             LABELS unit mpi)
