# `suspd web` (daemon/web): the listen address, the request guard, the command whitelist,
# the event fan-out, the gain table's JSON, the server in-process against a fake control
# socket, and the `suspd web` process end to end.
suspd_test(test_web SOURCES test_web_listen.cpp test_request_guard.cpp test_command_whitelist.cpp
           test_event_fanout.cpp test_gain_table_json.cpp test_web_server.cpp
           LIBS suspd_web LABELS unit)
target_include_directories(test_web PRIVATE ${PROJECT_SOURCE_DIR}/tests/socket)
# spawn() and read_text() are the process tests' own (tests/run/daemon_process.hpp).
suspd_test(test_web_process SOURCES test_web_process.cpp LIBS suspd_web suspd_recording LABELS process)
target_include_directories(test_web_process PRIVATE ${PROJECT_SOURCE_DIR}/tests/socket ${PROJECT_SOURCE_DIR}/tests/run)
target_compile_definitions(test_web_process PRIVATE SUSPD_BIN="$<TARGET_FILE:suspd>")
add_dependencies(test_web_process suspd)
