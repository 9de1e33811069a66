# jobs/sweep.py and jobs/slurm_sizing.py (the sweep tooling of issue 6), run by Debian's
# Python; the binary is passed for `winglbm check` (Slurm sizing, the inputs/sweeps points).
# job_scripts runs slurm_sizing.py against check --json and jobs/slurm_run.sh for real;
# scaling checks scaling_model.py against hand-computed halos and runs the scaling job scripts.
foreach(script sweep sweep_inputs job_scripts scaling)
  add_test(NAME jobs_${script}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_${script}.py
                   $<TARGET_FILE:winglbm>)
  set_tests_properties(jobs_${script} PROPERTIES LABELS unit TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/jobs;OMPI_MCA_mpi_yield_when_idle=1")
endforeach()

# Every shell script under jobs/ parses (bash -n): most run only on a cluster or for minutes
# (slurm_run.sh also runs, in job_scripts).
file(GLOB job_scripts ${PROJECT_SOURCE_DIR}/jobs/*.sh)
foreach(script ${job_scripts})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME jobs_syntax_${name} COMMAND bash -n ${script})
  set_tests_properties(jobs_syntax_${name} PROPERTIES LABELS unit)
endforeach()

# jobs/line_layout.cpp is a measurement that jobs/bench_line_layout.sh builds and runs on its
# own; built here too, so that it keeps compiling with the project's flags.
add_executable(jobs_line_layout ${PROJECT_SOURCE_DIR}/jobs/line_layout.cpp)
target_link_libraries(jobs_line_layout PRIVATE winglbm_flags)
