suspd_test(test_run SOURCES test_supervisor_faults.cpp test_live_gains.cpp test_daemon_config.cpp
           test_loop_no_alloc.cpp
           LIBS suspd_daemon LABELS unit)
# Whole-process tests: the real daemon on the simulated bench, signalled from outside.
suspd_test(test_daemon_process SOURCES test_daemon_process.cpp LIBS suspd_daemon LABELS process)
target_compile_definitions(test_daemon_process PRIVATE SUSPD_BIN="$<TARGET_FILE:suspd>" SUSPCTL_BIN="$<TARGET_FILE:suspctl>")
add_dependencies(test_daemon_process suspd suspctl)
