# Numbered examples; each examples/NN_name.cpp becomes example_NN_name and is run by CI. Each links
# only the modules it uses, and the layering check below fails the configure if it includes a
# header of any other: so example 03 proves that planning with Hybrid A* and scoring the path needs
# neither PPO nor the network.
set(example_01_load_and_render_modules io render)
set(example_02_drive_the_env_modules io env)
set(example_03_plan_with_hybrid_astar_modules core io planners score)
set(example_05_core_only_modules core)  # header-only: the INTERFACE target parkbench::core alone
file(GLOB example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(source ${example_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(example_${name} ${source})
  set(modules ${example_${name}_modules})
  if(modules)
    parkbench_check_includes("example ${name}" "${source}" "${modules}")
    list(TRANSFORM modules PREPEND parkbench::)
    target_link_libraries(example_${name} PRIVATE ${modules} parkbench_warnings)
  else()
    target_link_libraries(example_${name} PRIVATE parkbench::parkbench parkbench_warnings)
  endif()
  target_compile_definitions(example_${name} PRIVATE
    PARKBENCH_EXAMPLE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
    PARKBENCH_EXAMPLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
