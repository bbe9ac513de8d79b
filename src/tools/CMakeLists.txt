# Each src/tools/parkbench_NAME.cpp is one command-line tool, built into build/bin/.
find_package(spdlog REQUIRED)
file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/parkbench_*.cpp)
foreach(source ${tool_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source} ${CMAKE_CURRENT_SOURCE_DIR}/cli_common.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE parkbench::parkbench spdlog::spdlog parkbench_warnings)
  if(name STREQUAL "parkbench_eval")
    # Where --suite NAME finds configs/suites/NAME.json (docs/suite.md).
    target_compile_definitions(${name} PRIVATE
      PARKBENCH_SOURCE_SUITE_DIR="${PROJECT_SOURCE_DIR}/configs/suites"
      PARKBENCH_INSTALL_SUITE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/parkbench/suites")
  endif()
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
