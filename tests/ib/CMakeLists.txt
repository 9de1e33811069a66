winglbm_test(test_ib_peskin_delta SOURCES test_peskin_delta.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_ib_lagrangian_points SOURCES test_lagrangian_points.cpp PROCESSES 1 LABELS unit)
