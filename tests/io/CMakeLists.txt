winglbm_test(test_io_config SOURCES test_config.cpp PROCESSES 1 LABELS unit)
