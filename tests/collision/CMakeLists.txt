# The collision operators (include/winglbm/collision/): BGK, TRT, MRT, and their flows.
winglbm_test(test_collision SOURCES test_collision.cpp test_collision_config.cpp PROCESSES 1
             LABELS unit)
winglbm_test(test_collision_poiseuille SOURCES test_collision_poiseuille.cpp PROCESSES 1 2
             LABELS verification mpi)
winglbm_test(test_collision_flows SOURCES test_collision_flows.cpp PROCESSES 1 2
             LABELS verification mpi)
# Reference: the 1-rank run (MPI_COMM_SELF), so 2 and 4 ranks only.
winglbm_test(test_collision_rank_invariance SOURCES test_collision_rank_invariance.cpp
             PROCESSES 2 4 LABELS verification mpi)
winglbm_test(test_collision_two_level SOURCES test_collision_two_level.cpp PROCESSES 1 2
             LABELS verification mpi)
