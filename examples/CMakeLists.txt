# Numbered examples; each examples/NN_name.cpp becomes example_NN_name and is run by CI.
file(GLOB example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(source ${example_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(example_${name} ${source})
  if(name MATCHES "core_only$")  # header-only: the INTERFACE target parkbench::core alone
    target_link_libraries(example_${name} PRIVATE parkbench::core parkbench_warnings)
  else()
    target_link_libraries(example_${name} PRIVATE parkbench::parkbench parkbench_warnings)
  endif()
  target_compile_definitions(example_${name} PRIVATE
    PARKBENCH_EXAMPLE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
    PARKBENCH_EXAMPLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
