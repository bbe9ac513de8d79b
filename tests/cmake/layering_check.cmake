cmake_minimum_required(VERSION 3.21)  # as the project: IN_LIST, list(POP_FRONT)
# cmake -P: the layering check of src/cmake/module_includes.cmake on a made-up tree. Module 'high'
# links 'mid', which links 'low'; a 'mid' file including a 'high' header must fail the check, and
# including 'low' (through the closure) must pass. Run by CTest (tests/CMakeLists.txt).
set(PROJECT_SOURCE_DIR ${CMAKE_CURRENT_BINARY_DIR}/layering_tree)
include(${CMAKE_CURRENT_LIST_DIR}/../../src/cmake/module_includes.cmake)
set_property(GLOBAL PROPERTY PARKBENCH_DEPS_high mid)
set_property(GLOBAL PROPERTY PARKBENCH_DEPS_mid low)
set_property(GLOBAL PROPERTY PARKBENCH_DEPS_low "")
file(WRITE ${PROJECT_SOURCE_DIR}/good.cpp "#include \"parkbench/low/a.hpp\"\n#include \"parkbench/mid/b.hpp\"\n")
file(WRITE ${PROJECT_SOURCE_DIR}/bad.cpp "#include \"parkbench/low/a.hpp\"\n#include \"parkbench/high/c.hpp\"\n")
parkbench_check_includes("module 'mid'" "${PROJECT_SOURCE_DIR}/good.cpp" mid)
message(STATUS "the closure passes")
parkbench_check_includes("module 'mid'" "${PROJECT_SOURCE_DIR}/bad.cpp" mid)  # fails here
message(STATUS "not reached")
