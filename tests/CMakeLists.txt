find_package(Catch2 2 REQUIRED)
include(Catch)

# Shared main: prints the random seed so that any randomised failure can be replayed.
add_library(parkbench_test_main STATIC main.cpp allocation_counter.cpp)
target_link_libraries(parkbench_test_main PUBLIC Catch2::Catch2 PRIVATE parkbench_warnings)
target_compile_definitions(parkbench_test_main PUBLIC
  PARKBENCH_TEST_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared/parkbench/rear_in"
  PARKBENCH_TEST_TPCAP_DIR="${PROJECT_SOURCE_DIR}/../shared/tpcap"
  PARKBENCH_TEST_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  PARKBENCH_TEST_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  PARKBENCH_TEST_BUILD_DIR="${PROJECT_BINARY_DIR}" PARKBENCH_TEST_CMAKE="${CMAKE_COMMAND}")
target_include_directories(parkbench_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# All tests/MODULE/test_*.cpp of a module form one executable, test_MODULE, linked to
# parkbench_MODULE_lib only, so that a test builds without the modules it does not use. One
# executable per module (not per file), compiled as one unity translation unit, keeps the build
# short: the parkbench, Eigen, Boost and Catch2 headers are parsed once per module, not once per
# file (403 s of compiler time for the tests before, 180 s after, on this 2-core machine; helpers
# that two files of a module share live in test_support.hpp, names private to a file are unique).
set(test_modules core io env rl planners score learned render config eval generator train
    classic_control trajectory)
if(PARKBENCH_MPI)
  list(APPEND test_modules mpi)  # tests/mpi/: mpirun -np 2 against one process
endif()
foreach(module ${test_modules})
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/test_*.cpp)
  if(NOT test_sources)
    continue()
  endif()
  set(name test_${module})
  add_executable(${name} ${test_sources})
  # tests/config/ checks the JSON form of every config struct, so it links them all.
  set(module_lib parkbench_${module}_lib)
  if(module STREQUAL "config")
    set(module_lib parkbench::parkbench)
  endif()
  target_link_libraries(${name} PRIVATE ${module_lib} parkbench_io_lib parkbench_test_main
                        parkbench_warnings)
  target_precompile_headers(${name} PRIVATE <catch2/catch.hpp>)
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  # --warn NoTests: a test whose name CTest cannot pass back to Catch (a ';' splits it, as a
  # CMake list) matches no test case, and fails instead of passing without running.
  # SKIP_REGULAR_EXPRESSION: the line test::report_skip prints (test_support.hpp) makes CTest
  # count the case as skipped, e.g. for want of the ParkBench data, instead of passed.
  catch_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       EXTRA_ARGS --warn NoTests
                       PROPERTIES LABELS ${module} SKIP_REGULAR_EXPRESSION "PARKBENCH_TEST_SKIPPED:")
endforeach()
# The command-line tools' tests (tests/tools/): they run the built tools, so they link no module
# of their own, and building them builds the tools.
file(GLOB tool_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_*.cpp)
if(tool_test_sources AND PARKBENCH_BUILD_TOOLS)
  add_executable(test_tools ${tool_test_sources})
  target_link_libraries(test_tools PRIVATE parkbench_io_lib parkbench_test_main parkbench_warnings)
  add_dependencies(test_tools parkbench_eval parkbench_train parkbench_ppo_check)
  catch_discover_tests(test_tools WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       EXTRA_ARGS --warn NoTests
                       PROPERTIES LABELS tools SKIP_REGULAR_EXPRESSION "PARKBENCH_TEST_SKIPPED:")
endif()
if(PARKBENCH_MPI)
  target_compile_definitions(test_mpi PRIVATE PARKBENCH_TEST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# The layering check (src/cmake/module_includes.cmake) fails on an include of an unlinked module.
add_test(NAME layering_check_catches_an_unlinked_include
         COMMAND ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/layering_check.cmake
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(layering_check_catches_an_unlinked_include PROPERTIES
  PASS_REGULAR_EXPRESSION "the closure passes.*layering broken:.*bad.cpp.*module 'high' is not linked by module 'mid'"
  FAIL_REGULAR_EXPRESSION "not reached")

# The scripts that make the docs' comparison tables (tests/scripts/): plain python3, no packages.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  file(GLOB script_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_*.py)
  foreach(test ${script_tests})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME scripts.${name} COMMAND ${Python3_EXECUTABLE} ${test})
    set_tests_properties(scripts.${name} PROPERTIES LABELS scripts
                         ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
  endforeach()
endif()
