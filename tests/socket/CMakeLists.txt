# The control socket, its protocol and suspctl.
#
# Teammates' daemon/ sources are in flux, so the socket's own sources are compiled here
# instead of linking all of suspd_daemon (swap LIBS to suspd_daemon once it builds).
add_library(suspd_socket_dev STATIC
  ${PROJECT_SOURCE_DIR}/daemon/src/control_protocol.cpp
  ${PROJECT_SOURCE_DIR}/daemon/src/control_socket.cpp)
target_include_directories(suspd_socket_dev PUBLIC ${PROJECT_SOURCE_DIR}/daemon/include)
target_link_libraries(suspd_socket_dev PUBLIC nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads)

# suspctl, run as a subprocess by the tests: the lead's target if daemon/ defines it,
# else a stand-in built from the same source.
if(TARGET suspctl)
  set(SUSPCTL_TARGET suspctl)
else()
  add_executable(suspctl_dev ${PROJECT_SOURCE_DIR}/daemon/suspctl.cpp)
  target_link_libraries(suspctl_dev PRIVATE suspd_socket_dev CLI11::CLI11)
  set(SUSPCTL_TARGET suspctl_dev)
endif()

suspd_test(test_control_protocol SOURCES test_control_protocol.cpp LIBS suspd_socket_dev LABELS unit)
suspd_test(test_control_socket SOURCES test_control_socket.cpp test_suspctl.cpp LIBS suspd_socket_dev LABELS unit)
target_compile_definitions(test_control_socket PRIVATE SUSPCTL_PATH="$<TARGET_FILE:${SUSPCTL_TARGET}>")
add_dependencies(test_control_socket ${SUSPCTL_TARGET})
