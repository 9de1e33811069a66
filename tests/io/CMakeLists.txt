winglbm_test(test_io_config SOURCES test_config.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_io_level_io SOURCES test_level_io.cpp PROCESSES 1 2 LABELS unit mpi)
