# control/: pure computation, Eigen and the standard library only.
file(GLOB SUSPD_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(suspd_control STATIC ${SUSPD_CONTROL_SOURCES})
target_include_directories(suspd_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(suspd_control PUBLIC Eigen3::Eigen)
# Fixed-size Eigen only: any dynamic allocation inside Eigen is a bug.
target_compile_definitions(suspd_control PUBLIC EIGEN_MAX_ALIGN_BYTES=16)
