winglbm_test(test_io_config SOURCES test_config.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_io_level_io SOURCES test_level_io.cpp PROCESSES 1 2 LABELS unit mpi)
winglbm_test(test_io_field_file SOURCES test_field_file.cpp PROCESSES 1 2 LABELS unit mpi)
# The XDMF of the 2-rank run above, parsed as XML by Python (after it ran).
add_test(NAME io_xmf_parses COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_xmf.py
                                    ${CMAKE_CURRENT_BINARY_DIR}/field_file_np2.xmf)
set_tests_properties(io_xmf_parses PROPERTIES LABELS unit DEPENDS test_io_field_file_np2)
winglbm_test(test_io_checkpoint SOURCES test_checkpoint.cpp PROCESSES 1 2 LABELS unit mpi)
winglbm_test(test_io_direct_write SOURCES test_direct_write.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_io_time_series SOURCES test_time_series.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_io_restart_check SOURCES test_restart_check.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_io_run_lock SOURCES test_run_lock.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_io_json_read SOURCES test_json_read.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_io_progress SOURCES test_progress.cpp PROCESSES 1 LABELS unit)
# ParaView and xarray, as a user opens a run's output (Debian's paraview, python3-paraview,
# xvfb, python3-xarray, python3-h5netcdf; scripts/setup.sh installs them).
add_test(NAME io_short_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/short_run.sh $<TARGET_FILE:winglbm>
                 ${WINGLBM_INPUTS}/default_revolving_re100_a45.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/short_run ${WINGLBM_MPIEXEC} ${WINGLBM_MPIEXEC_FLAGS})
set_tests_properties(io_short_run PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 300
                                             FIXTURES_SETUP short_run)
add_test(NAME io_paraview
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_paraview.py
                 ${CMAKE_CURRENT_BINARY_DIR}/short_run ${CMAKE_CURRENT_BINARY_DIR}/paraview_q.png)
add_test(NAME io_xarray COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_xarray.py
                                ${CMAKE_CURRENT_BINARY_DIR}/short_run)
set_tests_properties(io_paraview io_xarray PROPERTIES LABELS unit TIMEOUT 300
                                                      FIXTURES_REQUIRED short_run)
add_test(NAME io_fields_xmf_parses
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_xmf.py
                 ${CMAKE_CURRENT_BINARY_DIR}/short_run/fields.xmf)
set_tests_properties(io_fields_xmf_parses PROPERTIES LABELS unit FIXTURES_REQUIRED short_run)
