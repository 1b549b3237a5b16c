# One Catch2 main, compiled once, shared by every test binary.
add_library(suspd_catch_main OBJECT support/catch_main.cpp)
target_link_libraries(suspd_catch_main PUBLIC Catch2::Catch2)

# Whole-heap allocation counter (malloc/calloc/realloc/free and operator new).
add_library(suspd_no_alloc STATIC support/no_alloc.cpp)
target_include_directories(suspd_no_alloc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

# suspd_test(NAME SOURCES... LIBS ...): a Catch2 binary registered with CTest per test case.
function(suspd_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE suspd_catch_main suspd_no_alloc ${T_LIBS})
  target_compile_definitions(${name} PRIVATE SUSPD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}")
endfunction()

foreach(room control sim drivers config daemon closed_loop socket run replay report export identify tune experiment telemetry web web_e2e vm fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/CMakeLists.txt)
    add_subdirectory(${room})
  endif()
endforeach()

# The Debian package built from this tree (CPack).
add_subdirectory(package)
