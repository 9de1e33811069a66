winglbm_test(test_analysis_qcriterion SOURCES test_qcriterion.cpp PROCESSES 1 2 4
             LABELS unit mpi)
