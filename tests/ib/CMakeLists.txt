winglbm_test(test_ib_peskin_delta SOURCES test_peskin_delta.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_ib_lagrangian_points SOURCES test_lagrangian_points.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_ib_multi_direct_forcing SOURCES test_multi_direct_forcing.cpp PROCESSES 1 2 4 LABELS unit mpi)
winglbm_test(test_ib_revolving_slip SOURCES test_revolving_slip.cpp PROCESSES 2
             LABELS verification mpi)
winglbm_test(test_ib_forcing_local SOURCES test_forcing_local.cpp PROCESSES 1 LABELS unit)
