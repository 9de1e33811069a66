winglbm_test(test_io_config SOURCES test_config.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_io_level_io SOURCES test_level_io.cpp PROCESSES 1 2 LABELS unit mpi)
winglbm_test(test_io_field_file SOURCES test_field_file.cpp PROCESSES 1 2 LABELS unit mpi)
# The XDMF of the 2-rank run above, parsed as XML by Python (after it ran).
add_test(NAME io_xmf_parses COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_xmf.py
                                    ${CMAKE_CURRENT_BINARY_DIR}/field_file_np2.xmf)
set_tests_properties(io_xmf_parses PROPERTIES LABELS unit DEPENDS test_io_field_file_np2)
winglbm_test(test_io_checkpoint SOURCES test_checkpoint.cpp PROCESSES 1 2 LABELS unit mpi)
winglbm_test(test_io_time_series SOURCES test_time_series.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_io_restart_check SOURCES test_restart_check.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_io_run_lock SOURCES test_run_lock.cpp PROCESSES 1 LABELS unit)
