# `winglbm run` end to end: restart equivalence, SIGTERM, interrupted checkpoint writes,
# refused restarts.
foreach(t equivalence sigterm abort mismatch fields streaming streaming_two_level energy pair)
  add_test(NAME app_restart_${t}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart.sh $<TARGET_FILE:winglbm>
                   ${WINGLBM_INPUTS}/default_revolving_re100_a45.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/${t} ${t})
  set_tests_properties(app_restart_${t} PROPERTIES PROCESSORS 2 LABELS "mpi;unit" TIMEOUT 600)
endforeach()

# check's memory estimate against the allocation it predicts.
winglbm_test(test_app_plan_memory SOURCES test_plan_memory.cpp PROCESSES 1 2 LABELS unit mpi)
target_compile_definitions(test_app_plan_memory PRIVATE WINGLBM_INPUTS="${WINGLBM_INPUTS}")

# The health check (finite populations, mass, fastest node) against a node-by-node reference.
winglbm_test(test_app_health SOURCES test_health.cpp PROCESSES 1 2 LABELS unit mpi)

# Free flight: restart across block shifts, the block stopped by a wall.
foreach(t restart translate wall streaming pair)
  add_test(NAME app_free_flight_${t}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/free_flight.sh $<TARGET_FILE:winglbm>
                   ${WINGLBM_INPUTS}/flapping_re1190_nm336_free_reduced.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/free_flight_${t} ${t})
  set_tests_properties(app_free_flight_${t} PROPERTIES PROCESSORS 2 LABELS "mpi;verification"
                                                       TIMEOUT 600)
endforeach()

# Free flight: fluid + body momentum against the impulse of gravity.
winglbm_test(test_app_momentum_budget SOURCES test_momentum_budget.cpp PROCESSES 2
             LABELS verification mpi)

# Long runs' faults: mid-period restarts, killed ranks, full disks, divergence, corrupt or
# foreign restart files (long_runs.sh says what each checks). full_tmpfs needs mount.
foreach(t period_means kill_midrun kill_checkpoint full_checkpoint full_fields full_tmpfs
          diverge mach checkpoint_once corrupt)
  add_test(NAME app_long_runs_${t}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/long_runs.sh $<TARGET_FILE:winglbm>
                   ${WINGLBM_INPUTS}/default_revolving_re100_a45.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/long_runs_${t} ${t})
  set_tests_properties(app_long_runs_${t} PROPERTIES PROCESSORS 2 LABELS "mpi;verification"
                                                     TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()

# bench --calibrate's file and check's estimate from it (jobs/slurm_sizing.py's rate).
add_test(NAME app_calibration
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_calibration.py
                 $<TARGET_FILE:winglbm>)
set_tests_properties(app_calibration PROPERTIES LABELS unit TIMEOUT 300
                                                ENVIRONMENT OMPI_MCA_mpi_yield_when_idle=1)

# run --profile's phase table and summary.json's "profile": a partition of the run's time.
add_test(NAME app_run_profile
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_run_profile.py
                 $<TARGET_FILE:winglbm> ${WINGLBM_MPIEXEC} ${WINGLBM_MPIEXEC_FLAGS})
set_tests_properties(app_run_profile PROPERTIES PROCESSORS 2 LABELS "mpi;unit" TIMEOUT 300
                                                ENVIRONMENT OMPI_MCA_mpi_yield_when_idle=1)

# The run's choice of pairing its coarse steps, against a clock set by the test.
winglbm_test(test_app_pair_choice SOURCES test_pair_choice.cpp PROCESSES 1 2 LABELS unit mpi)
