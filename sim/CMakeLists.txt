# sim/: the physical model of the bench (plant, roads, sensors). Knows nothing of the control law.
file(GLOB SUSPD_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(suspd_sim STATIC ${SUSPD_SIM_SOURCES})
target_include_directories(suspd_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
