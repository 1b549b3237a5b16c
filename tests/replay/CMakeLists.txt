# tests/replay: the replay backend and `suspd replay` (identity, differences, refusals),
# and the live replay (`suspd run --backend replay`) as a whole process.
suspd_test(test_replay SOURCES test_replay.cpp test_replay_daq.cpp test_sim_record.cpp
           LIBS suspd_offline suspd_service LABELS unit)
add_test(NAME "replay: a daemon run on the simulated bench replays bit-identically, live and flat out"
  COMMAND ${CMAKE_COMMAND} -DSUSPD=$<TARGET_FILE:suspd> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/replay-run -P ${CMAKE_CURRENT_SOURCE_DIR}/replay_run.cmake)
set_tests_properties("replay: a daemon run on the simulated bench replays bit-identically, live and flat out"
  PROPERTIES LABELS process TIMEOUT 120)
