# drivers/: the DAQ interface, unit conversion, and the comedi / sim / replay backends.
file(GLOB SUSPD_DRIVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(suspd_drivers STATIC ${SUSPD_DRIVERS_SOURCES})
target_include_directories(suspd_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(suspd_drivers PUBLIC suspd_sim PRIVATE PkgConfig::COMEDI)
