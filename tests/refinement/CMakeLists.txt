# The fine/coarse multi-block grid (include/winglbm/refinement/).
winglbm_test(test_refinement_lagrange SOURCES test_lagrange.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_refinement_plan SOURCES test_interface_plan.cpp PROCESSES 1 2 4
             LABELS unit mpi)
winglbm_test(test_refinement_poiseuille SOURCES test_two_level_poiseuille.cpp PROCESSES 1 2
             LABELS verification mpi)
winglbm_test(test_refinement_taylor_green SOURCES test_two_level_taylor_green.cpp PROCESSES 1 2
             LABELS verification mpi)
winglbm_test(test_refinement_mass SOURCES test_two_level_mass.cpp PROCESSES 2
             LABELS verification mpi)
# Reference: the 1-rank run (MPI_COMM_SELF), so 2 and 4 ranks only.
winglbm_test(test_refinement_rank_invariance SOURCES test_two_level_rank_invariance.cpp
             PROCESSES 2 4 LABELS verification mpi)
winglbm_test(test_refinement_stability SOURCES test_two_level_stability.cpp PROCESSES 2
             LABELS verification mpi)
winglbm_test(test_refinement_block_shift SOURCES test_block_shift.cpp PROCESSES 1 2 4
             LABELS unit mpi)
winglbm_test(test_refinement_uniformity SOURCES test_two_level_uniformity.cpp PROCESSES 1 2 4
             LABELS verification mpi)
winglbm_test(test_refinement_operators SOURCES test_operators.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_refinement_node_simd SOURCES test_node_simd.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_refinement_two_level_pair SOURCES test_two_level_pair.cpp PROCESSES 1 2 4
             LABELS unit mpi)
winglbm_test(test_refinement_two_level_x_ends SOURCES test_two_level_x_ends.cpp PROCESSES 1 2 4
             LABELS unit mpi)
winglbm_test(test_refinement_two_level_unswept SOURCES test_two_level_unswept.cpp
             PROCESSES 1 2 4 LABELS unit mpi)
