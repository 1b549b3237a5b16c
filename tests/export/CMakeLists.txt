# tests/export: `suspd export` (daemon/recording/src/csv_export.cpp, mat_export.cpp,
# daemon/commands/export_command.cpp). The command's source is compiled into the test, so
# its exit statuses and output files are checked in-process.
suspd_test(test_export SOURCES test_export.cpp ${PROJECT_SOURCE_DIR}/daemon/commands/export_command.cpp
           LIBS suspd_recording suspd_service CLI11::CLI11 LABELS unit)
target_include_directories(test_export PRIVATE ${PROJECT_SOURCE_DIR}/daemon/commands ${PROJECT_SOURCE_DIR}/tests/daemon)

# The suspd binary on make_recordings' files (clean, corrupt, torn): the MAT file as
# scipy.io.loadmat reads it must hold the same values as the CSV and as the C++ reader
# (expected.json), every class as documented; events, exit statuses, foreign and unwritable
# files. Debian's python3 (python3-scipy); without scipy the test is skipped (exit 77).
find_program(SUSPD_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(SUSPD_SYSTEM_PYTHON3 python3)
if(SUSPD_SYSTEM_PYTHON3)
  add_test(NAME "export: suspd export writes a MAT file scipy reads with the CSV's values, and its events"
    COMMAND ${SUSPD_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_export.py $<TARGET_FILE:suspd>
      $<TARGET_FILE:make_recordings> ${CMAKE_CURRENT_BINARY_DIR}/check-export)
  set_tests_properties("export: suspd export writes a MAT file scipy reads with the CSV's values, and its events"
    PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
