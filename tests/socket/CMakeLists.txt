# The control socket, its protocol and suspctl (sources in daemon/, built into suspd_daemon).

# suspctl, run as a subprocess by the tests: daemon/'s target, or a stand-in built from
# the same source if daemon/CMakeLists.txt does not define it.
if(TARGET suspctl)
  set(SUSPCTL_TARGET suspctl)
else()
  add_executable(suspctl_dev ${PROJECT_SOURCE_DIR}/daemon/suspctl.cpp)
  target_link_libraries(suspctl_dev PRIVATE suspd_daemon)
  set(SUSPCTL_TARGET suspctl_dev)
endif()

suspd_test(test_control_protocol SOURCES test_control_protocol.cpp LIBS suspd_daemon LABELS unit)
suspd_test(test_control_socket SOURCES test_control_socket.cpp test_suspctl.cpp LIBS suspd_daemon LABELS unit)
target_compile_definitions(test_control_socket PRIVATE SUSPCTL_PATH="$<TARGET_FILE:${SUSPCTL_TARGET}>")
add_dependencies(test_control_socket ${SUSPCTL_TARGET})
