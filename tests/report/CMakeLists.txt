# tests/report: `suspd report` (daemon/offline/src/report*.cpp, daemon/commands/report_command.cpp).
# The command's source is compiled in too, so its exit statuses are checked in-process.
suspd_test(test_report SOURCES test_report.cpp test_report_experiment.cpp
           ${PROJECT_SOURCE_DIR}/daemon/commands/report_command.cpp
           LIBS suspd_offline suspd_service CLI11::CLI11 yaml-cpp LABELS unit)
target_include_directories(test_report PRIVATE ${PROJECT_SOURCE_DIR}/daemon/commands ${PROJECT_SOURCE_DIR}/tests/daemon)
# Debian's python3 (python3-matplotlib) draws the figure; without it the PNG checks are skipped.
find_program(SUSPD_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(SUSPD_SYSTEM_PYTHON3 python3)
if(SUSPD_SYSTEM_PYTHON3)
  set(_report_python ${SUSPD_SYSTEM_PYTHON3})
else()
  set(_report_python "")
endif()
target_compile_definitions(test_report PRIVATE SUSPD_TEST_PYTHON="${_report_python}")

# The whole path: `suspd run` on the simulated bench records a run armed with smc-ndob, and
# `suspd report --json` finds one smc-ndob segment with finite metrics (and a PNG when
# Debian's python3 has matplotlib).
add_test(NAME report_of_a_simulated_daemon_run
  COMMAND ${CMAKE_COMMAND} -DSUSPD=$<TARGET_FILE:suspd> -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/sim-run "-DPYTHON=${_report_python}" -P ${CMAKE_CURRENT_SOURCE_DIR}/report_sim_run.cmake)
set_tests_properties(report_of_a_simulated_daemon_run PROPERTIES LABELS unit TIMEOUT 120)
