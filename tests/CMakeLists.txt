find_package(Catch2 2 REQUIRED)
include(Catch)

# One Catch2 main shared by every test program.
add_library(gearval_catch_main STATIC catch_main.cpp)
target_link_libraries(gearval_catch_main PUBLIC Catch2::Catch2)
target_include_directories(gearval_catch_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# gearval_add_test(NAME name SOURCES ... LIBS ... LABELS ...)
function(gearval_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE gearval_catch_main ${T_LIBS} gearval_warnings)
  target_compile_definitions(${T_NAME} PRIVATE
    GEARVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GEARVAL_BINARY="$<TARGET_FILE:gearval>"
    GEARVAL_PYTHON="${GEARVAL_PYTHON}")
  # A test name ctest cannot pass back to Catch (a ';' splits it) must fail, not pass unrun.
  catch_discover_tests(${T_NAME} PROPERTIES LABELS "${T_LABELS}" FAIL_REGULAR_EXPRESSION "No test cases matched|No tests ran")
endfunction()

add_subdirectory(util)
add_subdirectory(analytic)
add_subdirectory(harness)
foreach(module meshing fem reports slurm reliability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
