suspd_test(test_run SOURCES test_supervisor_faults.cpp test_live_gains.cpp test_daemon_config.cpp
           test_loop_no_alloc.cpp test_loop_timing.cpp test_experiment_commands.cpp
           LIBS suspd_service suspd_offline LABELS unit)
# Whole-process tests: the real daemon on the simulated bench, signalled from outside.
suspd_test(test_daemon_process SOURCES test_daemon_process.cpp test_daemon_safety.cpp
           test_daemon_startup.cpp test_record_start.cpp test_daemon_experiment.cpp LIBS suspd_recording suspd_protocol LABELS process)
target_compile_definitions(test_daemon_process PRIVATE SUSPD_BIN="$<TARGET_FILE:suspd>" SUSPCTL_BIN="$<TARGET_FILE:suspctl>")
add_dependencies(test_daemon_process suspd suspctl)

# The loop, the command path (LoopCommands -> lock-free mailbox -> loop), the snapshots,
# an experiment's marks and report thread, and the recorder under ThreadSanitizer: every
# library source built again with -fsanitize=thread into one archive, so no
# uninstrumented suspd code hides a race.
option(SUSPD_TSAN_TESTS "Build the ThreadSanitizer run of the daemon's threads" ON)
if(SUSPD_TSAN_TESTS AND NOT SUSPD_SANITIZE)
  file(GLOB _tsan_src CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/control/src/*.cpp ${PROJECT_SOURCE_DIR}/sim/src/*.cpp
    ${PROJECT_SOURCE_DIR}/drivers/src/*.cpp ${PROJECT_SOURCE_DIR}/config/src/*.cpp
    ${PROJECT_SOURCE_DIR}/daemon/*/src/*.cpp)
  # Not the web room: `suspd web` is another process (with its own library, cpp-httplib).
  list(FILTER _tsan_src EXCLUDE REGEX "/daemon/web/")
  add_library(suspd_tsan_all STATIC ${_tsan_src})
  target_include_directories(suspd_tsan_all PUBLIC
    ${PROJECT_SOURCE_DIR}/control/include ${PROJECT_SOURCE_DIR}/sim/include ${PROJECT_SOURCE_DIR}/drivers/include
    ${PROJECT_SOURCE_DIR}/config/include ${PROJECT_SOURCE_DIR}/daemon/realtime/include
    ${PROJECT_SOURCE_DIR}/daemon/recording/include ${PROJECT_SOURCE_DIR}/daemon/protocol/include
    ${PROJECT_SOURCE_DIR}/daemon/service/include ${PROJECT_SOURCE_DIR}/daemon/offline/include
    ${PROJECT_SOURCE_DIR}/daemon/tuning/include)
  target_compile_definitions(suspd_tsan_all PUBLIC EIGEN_MAX_ALIGN_BYTES=16
    SUSPD_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config" SUSPD_INSTALLED_CONFIG_DIR="/usr/share/suspd"
    SUSPD_INSTALLED_ETC_DIR="/etc/suspd")
  target_compile_options(suspd_tsan_all PUBLIC -fsanitize=thread -fno-omit-frame-pointer -O1 -g)
  target_link_options(suspd_tsan_all PUBLIC -fsanitize=thread)
  target_link_libraries(suspd_tsan_all PUBLIC Eigen3::Eigen yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json
    CLI11::CLI11 PkgConfig::COMEDI PkgConfig::MATIO PkgConfig::NLOPT ZLIB::ZLIB Threads::Threads)
  add_executable(test_run_tsan ${PROJECT_SOURCE_DIR}/tests/support/catch_main.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/no_alloc.cpp test_live_gains.cpp test_experiment_commands.cpp test_loop_no_alloc.cpp
    test_loop_timing.cpp ${PROJECT_SOURCE_DIR}/tests/socket/test_control_socket.cpp
    ${PROJECT_SOURCE_DIR}/tests/socket/test_socket_lanes.cpp ${PROJECT_SOURCE_DIR}/tests/replay/test_replay_daq.cpp)
  target_include_directories(test_run_tsan PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/tests/socket)
  target_compile_definitions(test_run_tsan PRIVATE SUSPD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_run_tsan PRIVATE suspd_tsan_all Catch2::Catch2)
  add_test(NAME run_tsan COMMAND test_run_tsan)
  set_tests_properties(run_tsan PROPERTIES LABELS tsan TIMEOUT 600
    ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1")
endif()
