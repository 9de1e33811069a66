winglbm_test(test_lbm_stream_collide SOURCES test_stream_collide.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_lbm_stream_collide_aa SOURCES test_stream_collide_aa.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_lbm_row_energy SOURCES test_row_energy.cpp PROCESSES 1 2 4 LABELS unit mpi)
winglbm_test(test_lbm_row_tap SOURCES test_row_tap.cpp PROCESSES 1 LABELS unit)
