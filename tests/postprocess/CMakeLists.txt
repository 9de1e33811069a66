# The Python post-processing (the postprocess package) on small synthetic files, run by Debian's
# Python (it has numpy, h5py, matplotlib, skimage) with the repository root on PYTHONPATH;
# no test but the round trip needs the C++ build.
foreach(script coefficients plot_history fields qcriterion figures figures_free_flight inputs)
  add_test(NAME postprocess_${script}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_${script}.py)
  set_tests_properties(postprocess_${script} PROPERTIES LABELS unit TIMEOUT 120
                                                        ENVIRONMENT "MPLBACKEND=Agg;PYTHONPATH=${PROJECT_SOURCE_DIR}")
endforeach()
# seven figure commands, each reading every synthetic run; figures 14 and 15: about twenty
set_tests_properties(postprocess_figures postprocess_figures_free_flight PROPERTIES TIMEOUT 300)
