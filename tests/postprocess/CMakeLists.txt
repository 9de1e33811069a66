# The Python post-processing (the postprocess package) on small synthetic files, run by Debian's
# Python (it has numpy, h5py, matplotlib, skimage) with the repository root on PYTHONPATH;
# only the round trip (below) needs the C++ build.
foreach(script coefficients plot_history fields qcriterion figures figures_free_flight inputs
               convergence_noise)
  add_test(NAME postprocess_${script}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_${script}.py)
  set_tests_properties(postprocess_${script} PROPERTIES LABELS unit TIMEOUT 300
                                                        ENVIRONMENT "MPLBACKEND=Agg;PYTHONPATH=${PROJECT_SOURCE_DIR}")
endforeach()
# seven figure commands, each reading every synthetic run; figures 14 and 15: about twenty
set_tests_properties(postprocess_figures postprocess_figures_free_flight PROPERTIES TIMEOUT 600)
# The C++ writer and the Python reader of the same files: two short real runs on 2 ranks.
add_test(NAME postprocess_round_trip
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_round_trip.py
                 $<TARGET_FILE:winglbm> ${CMAKE_CURRENT_BINARY_DIR}/round_trip ${WINGLBM_MPIEXEC}
                 ${WINGLBM_MPIEXEC_FLAGS})
set_tests_properties(postprocess_round_trip PROPERTIES LABELS "mpi;unit" PROCESSORS 2 TIMEOUT 300
                     ENVIRONMENT "MPLBACKEND=Agg;PYTHONPATH=${PROJECT_SOURCE_DIR};OMPI_MCA_mpi_yield_when_idle=1")
