# The live telemetry (daemon/service telemetry*): decimation, frames, segments, the hub, the
# socket's subscribe stream, and the loop's side staying allocation-free.

suspd_test(test_telemetry SOURCES test_telemetry_encoder.cpp test_telemetry_hub.cpp test_telemetry_socket.cpp
           test_telemetry_no_alloc.cpp test_metric_plant.cpp LIBS suspd_service LABELS unit)
target_include_directories(test_telemetry PRIVATE ${PROJECT_SOURCE_DIR}/tests/socket ${PROJECT_SOURCE_DIR}/tests/run)
