winglbm_test(test_lbm_stream_collide SOURCES test_stream_collide.cpp PROCESSES 1 LABELS unit)
winglbm_test(test_lbm_stream_collide_aa SOURCES test_stream_collide_aa.cpp PROCESSES 1 LABELS unit)
