# The command line: each class of bad input must exit with status 2 and a message that names
# the key; the good default input must pass `check` and `run`.
set(tg ${WINGLBM_INPUTS}/taylor_green_re100.toml)

winglbm_cli_test(cli_check_default EXPECT_RC 0 EXPECT_REGEX "tau_fine = 0.53.*: ok"
                 LABELS unit ARGS check ${tg})
winglbm_cli_test(cli_error_unknown_key EXPECT_RC 2 EXPECT_REGEX "grid\\.L_cels"
                 LABELS unit ARGS check ${WINGLBM_TEST_INPUTS}/unknown_key.toml)
winglbm_cli_test(cli_error_unknown_override EXPECT_RC 2 EXPECT_REGEX "flow\\.Reynolds"
                 LABELS unit ARGS check ${tg} --set flow.Reynolds=10)
winglbm_cli_test(cli_error_wrong_type EXPECT_RC 2 EXPECT_REGEX "flow\\.Re.*one hundred"
                 LABELS unit ARGS check ${WINGLBM_TEST_INPUTS}/wrong_type.toml)
winglbm_cli_test(cli_error_tau EXPECT_RC 2 EXPECT_REGEX "flow\\.Re.*tau"
                 LABELS unit ARGS run ${tg} --set flow.Re=1e15)
winglbm_cli_test(cli_error_mach EXPECT_RC 2 EXPECT_REGEX "time\\.period_steps.*Mach"
                 LABELS unit ARGS run ${tg} --set time.period_steps=100)
winglbm_cli_test(cli_error_rank_product EXPECT_RC 2 EXPECT_REGEX "parallel\\.ranks.*product"
                 PROCESSES 2 LABELS unit mpi ARGS run ${tg} --set parallel.ranks=[3,1,1])
winglbm_cli_test(cli_error_rank_fit EXPECT_RC 2 EXPECT_REGEX "parallel\\.ranks.*fits"
                 LABELS unit ARGS check ${tg} --ranks 64 --set parallel.ranks=[64,1,1])
winglbm_cli_test(cli_error_model EXPECT_RC 2 EXPECT_REGEX "case\\.model = \"translating\""
                 LABELS unit ARGS check ${tg} --set case.model=translating)
# In-place streaming on a two-level grid: check reports both levels in one population array.
winglbm_cli_test(cli_check_streaming_two_level EXPECT_RC 0
                 EXPECT_REGEX "level +coarse.*level +fine.*streaming aa \\(one population array\\).*: ok"
                 LABELS unit ARGS check ${WINGLBM_INPUTS}/default_revolving_re100_a45.toml
                 --set lattice.streaming=\"aa\")
# --pair takes auto, always or never, and not with --no-pair.
winglbm_cli_test(cli_error_pair_mode EXPECT_RC 2 EXPECT_REGEX "--pair.*sometimes"
                 LABELS unit ARGS run ${tg} --pair sometimes)
winglbm_cli_test(cli_error_pair_twice EXPECT_RC 2 EXPECT_REGEX "--no-pair.*--pair|--pair.*--no-pair"
                 LABELS unit ARGS run ${tg} --pair always --no-pair)
winglbm_cli_test(cli_run_default EXPECT_RC 0 EXPECT_REGEX "finished after 320 steps.*output in"
                 PROCESSES 2 LABELS unit mpi
                 ARGS run ${tg} --set time.periods=0.2 --out tg_short)

# The two-level grid (grid.fine_L > 0): check reports both levels and their split; run runs it;
# a block side that is odd in fine cells is refused, naming grid.fine_L.
winglbm_cli_test(cli_check_two_level EXPECT_RC 0
                 EXPECT_REGEX "coarse: 32 x 32 x 32.*fine: 33 x 33 x 33.*origin \\(16, 16, 16\\).*split 1 x 2 x 2 over 4 ranks.*MiB per rank.*: ok"
                 LABELS unit ARGS check ${tg} --ranks 4 --set grid.fine_L=2)
winglbm_cli_test(cli_error_fine_block_odd EXPECT_RC 2 EXPECT_REGEX "grid\\.fine_L = 1\\.0625.*even"
                 LABELS unit ARGS check ${tg} --set grid.fine_L=1.0625)
winglbm_cli_test(cli_run_two_level EXPECT_RC 0 EXPECT_REGEX "finished after 160 steps.*output in"
                 PROCESSES 2 LABELS unit mpi
                 ARGS run ${tg} --set grid.fine_L=2 --set time.periods=0.1 --out tg_two_level)

# `winglbm bench` (speed is judged by running it, not here): it runs, on one level and on two,
# and prints what the overhead lines and the phase table (with its least and most over the
# ranks) promise; bad options are refused.
# (No "[" in these regexes: CMake does not split a list inside square brackets.)
winglbm_cli_test(cli_bench_level EXPECT_RC 0 EXPECT_REGEX "level: best .*mlups=[0-9]"
                 LABELS unit ARGS bench --cells 16 --steps 2 --repeat 1)
winglbm_cli_test(cli_bench_two_level EXPECT_RC 0
                 EXPECT_REGEX "repeat 2: two-level.*least and most over the ranks.*fine->coarse restriction +[0-9.]+ ms +[0-9.]+ % +[0-9.]+ +[0-9.]+.*coupling \\(interface\\) overhead: .* median of the repeats.*multi-block overhead .* median of the repeats"
                 PROCESSES 2 LABELS unit mpi
                 ARGS bench --cells 32 --fine-fraction 0.25 --steps 2 --repeat 2)
winglbm_cli_test(cli_bench_ib EXPECT_RC 0
                 EXPECT_REGEX "immersed boundary, [0-9]+ points: .* ms per forcing.*ib: .* ms fixed \\+ .* us per point per forcing \\(2 ranks\\)"
                 PROCESSES 2 LABELS unit mpi ARGS bench --cells 24 --ib --steps 2 --repeat 1)
winglbm_cli_test(cli_bench_mrt EXPECT_RC 0 EXPECT_REGEX "periodic nodes, .*, double, aa, mrt.*mlups=[0-9]"
                 LABELS unit ARGS bench --cells 16 --steps 2 --repeat 1 --collision mrt)
winglbm_cli_test(cli_bench_calibrate_bgk_only EXPECT_RC 2
                 EXPECT_REGEX "--collision bgk, trt or mrt .got trt; bgk with --calibrate"
                 LABELS unit ARGS bench --cells 16 --calibrate --collision trt)
winglbm_cli_test(cli_bench_bad_fraction EXPECT_RC 2 EXPECT_REGEX "--fine-fraction in .0, 1. .got 1.5."
                 LABELS unit ARGS bench --cells 32 --fine-fraction 1.5)

# A second run on an output folder a live run holds (run.lock naming process 1 of this host,
# which always exists) is refused with exit 2, before it writes anything there.
string(JOIN " " launch ${WINGLBM_MPIEXEC} ${WINGLBM_MPIEXEC_FLAGS} -np 1)
add_test(NAME cli_run_refuses_locked_dir
         COMMAND bash -c "rm -rf locked && mkdir locked && printf 'host=%s\\npid=1\\nstarted=x\\n' \"$(cat /proc/sys/kernel/hostname)\" > locked/run.lock && ${launch} $<TARGET_FILE:winglbm> run ${tg} --out locked; rc=$?; ls locked; echo exit=$rc"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_run_refuses_locked_dir PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "is in use by process 1 on host .*run\\.lock.*exit=2"
  FAIL_REGULAR_EXPRESSION "config\\.toml")

# `check --json` (jobs/slurm_sizing.py reads it), run by Debian's Python.
add_test(NAME cli_check_json COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_check_json.py
                                     $<TARGET_FILE:winglbm>)
set_tests_properties(cli_check_json PROPERTIES LABELS unit)

# Malformed inputs generated from inputs/*.toml (tests/cli/fuzz_inputs.py): the fast subset;
# jobs/fuzz_sanitizers.sh runs the whole set under AddressSanitizer and UBSan.
add_test(NAME cli_fuzz_inputs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_inputs.py
                 $<TARGET_FILE:winglbm> ${WINGLBM_INPUTS} --fast --jobs 4)
set_tests_properties(cli_fuzz_inputs PROPERTIES LABELS unit TIMEOUT 300)

# The falling sphere: its validation inputs pass check (box, Ga, tau, how far it may fall), and
# a start outside the box is refused naming sphere.start_D.
winglbm_cli_test(cli_check_falling_sphere EXPECT_RC 0
                 EXPECT_REGEX "Ga = 28.54.*tau_fine = 0.571999.*96 x 193 x 96.*M - m_f = 452.389.*y -13.3038 D.*: ok"
                 LABELS unit ARGS check ${WINGLBM_INPUTS}/falling_sphere_re20.toml)
winglbm_cli_test(cli_error_sphere_start EXPECT_RC 2 EXPECT_REGEX "sphere\\.start_D.*component y"
                 LABELS unit
                 ARGS check ${WINGLBM_INPUTS}/falling_sphere_re20.toml --set sphere.start_D=[4,16,4])
# check says whether the coarse level's steps can go two per pass: yes with the ranks along z
# (the decomposition chooses 1 x 1 x 2 for the paper grid), no when a rank grid splits x.
set(paper ${WINGLBM_INPUTS}/flapping_re100_base.toml)
winglbm_cli_test(cli_check_pairs EXPECT_RC 0 EXPECT_REGEX "pairs +the coarse level two steps"
                 LABELS unit ARGS check ${paper} --ranks 2)
winglbm_cli_test(cli_check_no_pairs EXPECT_RC 0
                 EXPECT_REGEX "pairs +none, one coarse step per pass: the coarse level's ranks split x"
                 LABELS unit ARGS check ${paper} --ranks 2 --set parallel.ranks=[2,1,1])
