# Each src/tools/parkbench_NAME.cpp is one command-line tool, built into build/bin/.
find_package(spdlog REQUIRED)
# The tools' argument parsing (cli_common.hpp); header-only, Debian libcli11-dev. Linked to the
# tools alone: the library and its installed package do not need it.
find_package(CLI11 CONFIG REQUIRED)
# What every tool shares (cli_common.cpp: CLI11 set-up, logging; cli_paths.cpp: the output
# checks, the scenario folder's and the shipped policy's lookup; run_folder.cpp: the training
# tools' run folder),
# compiled once: it costs 11-17 s per compile, and there are eight tools.
add_library(parkbench_cli_common STATIC ${CMAKE_CURRENT_SOURCE_DIR}/cli_common.cpp
            ${CMAKE_CURRENT_SOURCE_DIR}/cli_paths.cpp ${CMAKE_CURRENT_SOURCE_DIR}/provenance.cpp
            ${CMAKE_CURRENT_SOURCE_DIR}/run_folder.cpp)
target_include_directories(parkbench_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(parkbench_cli_common PUBLIC parkbench::parkbench spdlog::spdlog CLI11::CLI11
                      PRIVATE parkbench_warnings)
file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/parkbench_*.cpp)
foreach(source ${tool_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE parkbench_cli_common parkbench_warnings)
  if(name STREQUAL "parkbench_eval")
    # Its command line (eval_flags), one run's set-up (eval_run) and a file per mode.
    foreach(part flags run compare compare_mode folder_mode suite_mode sweep sweep_mode watch)
      target_sources(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/eval_${part}.cpp)
    endforeach()
    # Where --suite NAME finds configs/suites/NAME.json (docs/suite.md).
    target_compile_definitions(${name} PRIVATE
      PARKBENCH_SOURCE_SUITE_DIR="${PROJECT_SOURCE_DIR}/configs/suites"
      PARKBENCH_INSTALL_SUITE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/parkbench/suites")
  endif()
  if(name STREQUAL "parkbench_train")
    target_sources(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/train_pipeline.cpp)
  endif()
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

# The shipped policy, for --planner rl without --policy (cli_paths.cpp: find_shipped_policy looks
# in <prefix>/share/parkbench/ beside the executable and in the configured install prefix).
set(PARKBENCH_DATA_SUBDIR ${CMAKE_INSTALL_DATADIR}/parkbench)
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/cli_paths.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  PARKBENCH_DATA_SUBDIR="${PARKBENCH_DATA_SUBDIR}"
  PARKBENCH_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/parkbench")
install(FILES ${PROJECT_SOURCE_DIR}/models/generalist/policy.pbck
        DESTINATION ${PARKBENCH_DATA_SUBDIR}/models/generalist)
# The ParkBench-trained policy of the paper's table, by name (--policy <share>/models/...).
install(FILES ${PROJECT_SOURCE_DIR}/models/ppo_cl_chunk_demo/policy.pbck
        DESTINATION ${PARKBENCH_DATA_SUBDIR}/models/ppo_cl_chunk_demo)
# The policy trained 3 cm clear of every obstacle, for plans a tracker drives (--policy ...).
install(FILES ${PROJECT_SOURCE_DIR}/models/clearance/policy.pbck
        DESTINATION ${PARKBENCH_DATA_SUBDIR}/models/clearance)
