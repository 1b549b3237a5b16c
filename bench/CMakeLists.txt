# Benchmarks: plain executables, not registered with CTest (they measure wall-clock time).
# Catch2's BENCHMARK is used; Google Benchmark is not assumed to be installed.
if(NOT TARGET Catch2::Catch2)
  find_package(Catch2 2 REQUIRED)
endif()

add_executable(suspd_bench_control bench_control.cpp)
target_link_libraries(suspd_bench_control PRIVATE suspd_control Catch2::Catch2)

add_executable(suspd_bench_sim bench_sim.cpp)
target_link_libraries(suspd_bench_sim PRIVATE suspd_offline Catch2::Catch2)

# `suspd export` of an hour at 1 kHz (3.6 M ticks): CSV, MAT, MAT compressed.
add_executable(suspd_bench_export bench_export.cpp)
target_link_libraries(suspd_bench_export PRIVATE suspd_recording)

add_executable(suspd_bench_replay bench_replay.cpp)
target_link_libraries(suspd_bench_replay PRIVATE suspd_offline suspd_service)
target_compile_definitions(suspd_bench_replay PRIVATE SUSPD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
