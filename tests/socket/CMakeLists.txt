# The control socket, its protocol and suspctl (daemon/protocol, daemon/service).

suspd_test(test_control_protocol SOURCES test_control_protocol.cpp LIBS suspd_protocol LABELS unit)
suspd_test(test_control_socket SOURCES test_control_socket.cpp test_suspctl.cpp test_socket_lanes.cpp
           test_recording_path.cpp LIBS suspd_service LABELS unit)
target_compile_definitions(test_control_socket PRIVATE SUSPCTL_PATH="$<TARGET_FILE:suspctl>")
add_dependencies(test_control_socket suspctl)
