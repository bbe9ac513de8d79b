# libFuzzer targets (-DPARKBENCH_FUZZ=ON, clang only; scripts/fuzz.sh builds and runs them):
# one per input format, plus the planner fuzzer. Everything of ours is instrumented with
# ASan + UBSan + libFuzzer's coverage (the top-level CMakeLists.txt adds the flags).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PARKBENCH_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
endif()
# Each links only the modules it needs, so that the file-format fuzzers build quickly.
set(fuzz_scenario_libs parkbench_env_lib parkbench_io_lib)
set(fuzz_tpcap_libs parkbench_env_lib parkbench_io_lib)
set(fuzz_path_libs parkbench_io_lib)
set(fuzz_config_libs parkbench::parkbench)
set(fuzz_checkpoint_libs parkbench_learned_lib parkbench_rl_lib)
set(fuzz_planners_libs parkbench::parkbench)
set(fuzz_sweep_libs parkbench::parkbench)
foreach(name scenario tpcap config checkpoint path planners sweep)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${fuzz_${name}_libs} spdlog::spdlog parkbench_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# The sweep reader lives with parkbench_eval (src/tools/eval_sweep.cpp) and uses the tools'
# shared parsing helpers: compiled in here, as the tools compile them.
find_package(CLI11 CONFIG REQUIRED)
set(tools ${PROJECT_SOURCE_DIR}/src/tools)
target_sources(fuzz_sweep PRIVATE ${tools}/eval_sweep.cpp ${tools}/eval_flags.cpp
                                  ${tools}/cli_common.cpp)
target_include_directories(fuzz_sweep PRIVATE ${tools})
target_link_libraries(fuzz_sweep PRIVATE CLI11::CLI11)
target_compile_definitions(fuzz_sweep PRIVATE PARKBENCH_DATA_SUBDIR="share/parkbench"
                                              PARKBENCH_INSTALL_DATADIR="/nonexistent")

# Seed corpora, made from the repository's own files at configure time (never from the
# ParkBench / TPCAP data, which may not be redistributed): build-dir/fuzz/seeds/<name>/.
set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
file(REMOVE_RECURSE ${seeds})
file(GLOB scenario_seeds ${PROJECT_SOURCE_DIR}/scenarios/*.json)
# TPCAP seeds: the loader's own test writes cases in the released layout; here two written ones
# (the competition's CSVs may not be redistributed).
file(GLOB_RECURSE config_seeds ${PROJECT_SOURCE_DIR}/experiments/*config.json
     ${PROJECT_SOURCE_DIR}/configs/*.json)
list(FILTER config_seeds EXCLUDE REGEX "demonstrations\\.json$")
file(GLOB checkpoint_seeds ${PROJECT_SOURCE_DIR}/models/*/policy.pbck
     ${PROJECT_SOURCE_DIR}/experiments/ablations/*/*.pbck ${PROJECT_SOURCE_DIR}/tests/data/*.pbck)
file(GLOB sweep_seeds ${PROJECT_SOURCE_DIR}/configs/sweeps/*.json
     ${PROJECT_SOURCE_DIR}/configs/suites/*.json)
file(COPY ${scenario_seeds} DESTINATION ${seeds}/scenario)
# Same file names in different folders: copy one by one under distinct names.
foreach(kind config checkpoint sweep)
  set(i 0)
  foreach(file ${${kind}_seeds})
    get_filename_component(ext ${file} EXT)
    configure_file(${file} ${seeds}/${kind}/seed_${i}${ext} COPYONLY)
    math(EXPR i "${i} + 1")
  endforeach()
endforeach()
file(WRITE ${seeds}/path/seed_0.json
     "{\"path\": [{\"x\": 1.0, \"y\": 2.0, \"heading\": 0.5, \"steer\": 0.1, \"direction\": 1},\n"
     "          {\"x\": 0.9, \"y\": 2.0, \"heading\": 0.5, \"direction\": -1}]}\n")
file(WRITE ${seeds}/path/seed_1.json "{\"path\": [{\"x\": 0, \"y\": 0, \"heading\": 0}]}\n")
file(WRITE ${seeds}/tpcap/seed_0.csv
     "1.5,-2.0,0.1,10.0,3.0,3.2,2,4,3,0,5,2,5,2,8,0,8,8,9,12,9,10,12\r\n")
file(WRITE ${seeds}/tpcap/seed_1.csv "0\n0\n0\n9\n1\n-3\n1\n3\n4\n4\n6\n4\n5\n6\n")
file(MAKE_DIRECTORY ${seeds}/planners)
