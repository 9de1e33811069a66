# The 1-rank run on MPI_COMM_SELF is the reference of the rank-invariance tests: they run on 2 to
# 4 ranks only, so that no test compares a run with itself.
winglbm_test(test_rank_invariance SOURCES test_rank_invariance.cpp PROCESSES 2 3 4
             LABELS mpi)
# The halo exchange overlapped with the interior sweep, against the old order (bitwise).
winglbm_test(test_halo_overlap SOURCES test_halo_overlap.cpp PROCESSES 1 2 3 4 LABELS mpi)
# The ghost exchange of streamed populations and the interface's point-to-point plans.
winglbm_test(test_population_halo SOURCES test_population_halo.cpp PROCESSES 1 2 4
             LABELS unit mpi)
winglbm_test(test_population_transfer SOURCES test_population_transfer.cpp PROCESSES 1 2 4
             LABELS unit mpi)
