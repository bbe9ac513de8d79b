# Google Benchmark suite (off by default: -DPARKBENCH_BUILD_BENCHMARKS=ON).
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE parkbench::parkbench benchmark::benchmark parkbench_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    PARKBENCH_BENCH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared/parkbench/rear_in"
    PARKBENCH_BENCH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
    PARKBENCH_BENCH_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
    PARKBENCH_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
