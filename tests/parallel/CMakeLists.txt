winglbm_test(test_rank_invariance SOURCES test_rank_invariance.cpp PROCESSES 1 2 3 4
             LABELS mpi)
