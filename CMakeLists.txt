cmake_minimum_required(VERSION 3.21)
project(parkbench VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Learned and classical path planning for tight parking spaces")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PARKBENCH_BUILD_TESTS "Build the Catch2 tests" ${PROJECT_IS_TOP_LEVEL})
option(PARKBENCH_BUILD_EXAMPLES "Build the numbered examples" ${PROJECT_IS_TOP_LEVEL})
option(PARKBENCH_BUILD_TOOLS "Build the command-line tools" ${PROJECT_IS_TOP_LEVEL})
option(PARKBENCH_BUILD_BENCHMARKS "Build the Google Benchmark suite" OFF)
option(PARKBENCH_WERROR "Treat warnings as errors in our own targets" ${PROJECT_IS_TOP_LEVEL})
option(PARKBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PARKBENCH_FUZZ "Build the libFuzzer targets of fuzz/ (clang; ASan + UBSan)" OFF)
option(PARKBENCH_NATIVE "Compile our own targets with -march=native (faster, not portable)" OFF)
option(PARKBENCH_PYTHON "Build the Python module parkbench (pybind11; docs/python.md)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)

include(GNUInstallDirs)

# Warnings and sanitizers apply to our own targets only, never to a consumer's.
add_library(parkbench_warnings INTERFACE)
target_compile_options(parkbench_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${PARKBENCH_WERROR}>:-Werror>)
if(PARKBENCH_NATIVE)
  # Opt-in only: wider SIMD for Eigen (AVX2/AVX-512), but the binaries run only on this CPU kind.
  # -ffp-contract=off: GCC would otherwise fuse a * b + c into FMAs wherever it likes, and code
  # paths that must agree bit for bit (fast_atan2 and its reference, MPI ranks against one
  # process, the geometry's boundary cases) would differ; Eigen's kernels use FMA explicitly.
  # GCC 12 reports false (maybe-)uninitialized warnings inside avx512fintrin.h (its `__Y = __Y`
  # idiom, inlined through Eigen's AVX-512 packets), which -Werror would turn into a failed build.
  # -fno-tree-slp-vectorize: GCC 12's SLP vectoriser with AVX drops the float rounding of
  # double(float(x)) at -O3 (test_acrobot catches it: Acrobot's float32 state); loops are still
  # vectorised, and Eigen's kernels are vectorised by hand.
  target_compile_options(parkbench_warnings INTERFACE -march=native -ffp-contract=off
                         -fno-tree-slp-vectorize -Wno-maybe-uninitialized -Wno-uninitialized)
endif()
if(PARKBENCH_SANITIZE)
  # GCC 12 reports false -Wmaybe-uninitialized inside std::function/<regex> once sanitizers
  # instrument the code; the sanitizers themselves are the stronger check here.
  target_compile_options(parkbench_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=all -Wno-maybe-uninitialized)
  target_link_options(parkbench_warnings INTERFACE -fsanitize=address,undefined)
endif()

if(PARKBENCH_FUZZ)  # fuzz/CMakeLists.txt, scripts/fuzz.sh
  target_compile_options(parkbench_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(parkbench_warnings INTERFACE -fsanitize=address,undefined)
endif()

# One static library per folder of src/; the umbrella target parkbench::parkbench links them all.
# parkbench_add_module(NAME DEPS ...) globs src/NAME/*.cpp into target parkbench_NAME_lib
# (exported as parkbench::NAME).
set(PARKBENCH_MODULES "")
function(parkbench_add_module name)
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  set(target parkbench_${name}_lib)
  if(sources)
    add_library(${target} STATIC ${sources})
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:parkbench_warnings>)
    set(scope PUBLIC)
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} ${scope} cxx_std_17)
  target_link_libraries(${target} ${scope} ${ARGN})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  add_library(parkbench::${name} ALIAS ${target})
  set(PARKBENCH_MODULES ${PARKBENCH_MODULES} ${target} PARENT_SCOPE)
  # For the layering check (src/cmake/module_includes.cmake): the parkbench modules linked.
  set(deps "")
  foreach(dep ${ARGN})
    if(dep MATCHES "^parkbench_(.+)_lib$")
      list(APPEND deps ${CMAKE_MATCH_1})
    endif()
  endforeach()
  set_property(GLOBAL PROPERTY PARKBENCH_DEPS_${name} ${deps})
  set_property(GLOBAL APPEND PROPERTY PARKBENCH_MODULE_NAMES ${name})
endfunction()
include(${PROJECT_SOURCE_DIR}/src/cmake/module_includes.cmake)

# The planning core (include/parkbench/core/): pose, vehicle, bicycle model, footprint, collision
# checker, Reeds-Shepp, scenario. Header-only (no src/core/), so parkbench::core is an INTERFACE
# target and a program can use the core by include path alone (examples/05_core_only.cpp).
parkbench_add_module(core Eigen3::Eigen Boost::headers)
parkbench_add_module(io parkbench_core_lib nlohmann_json::nlohmann_json spdlog::spdlog)
parkbench_add_module(env parkbench_core_lib Threads::Threads)
# The sector observation's per-point loop (src/env/world.cpp) vectorises only when the compiler
# may compute a floating-point value before the select that picks it. Nothing here reads the
# floating-point exception flags, and the computed bits stay the same. No contraction: its
# AVX-512 copy (FMA) must give the bits of the baseline one.
set_source_files_properties(src/env/world.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=off")
# Ranks of a data-parallel job (include/parkbench/mpi/, docs/cluster.md): MPI's world when built
# with PARKBENCH_MPI and started by mpirun, else one process; nothing above it includes <mpi.h>.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only; the C++ bindings are deprecated
find_package(MPI QUIET COMPONENTS CXX)
option(PARKBENCH_MPI "Data-parallel training and evaluation over MPI (needs e.g. Debian libopenmpi-dev)"
       ${MPI_CXX_FOUND})
parkbench_add_module(mpi parkbench_core_lib)
if(PARKBENCH_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "PARKBENCH_MPI=ON but MPI was not found (Debian: apt-get install libopenmpi-dev openmpi-bin)")
  endif()
  target_sources(parkbench_mpi_lib PRIVATE ${PROJECT_SOURCE_DIR}/src/mpi/openmpi/job.cpp)
  target_link_libraries(parkbench_mpi_lib PRIVATE MPI::MPI_CXX)
  message(STATUS "parkbench: MPI ${MPI_CXX_VERSION} found, data-parallel training enabled")
else()
  target_sources(parkbench_mpi_lib PRIVATE ${PROJECT_SOURCE_DIR}/src/mpi/single/job.cpp)
endif()
parkbench_add_module(rl parkbench_env_lib parkbench_io_lib parkbench_mpi_lib Eigen3::Eigen)
# Judging a path (include/parkbench/score/): success criteria, metrics, perturbed scenes. Core
# only, so a search-only program scores its paths without linking any planner or PPO.
parkbench_add_module(score parkbench_core_lib)
# The search planners (Hybrid A*, primitive A*, OMPL): no PPO or network code. They accept a
# path by the evaluation's own test (score).
parkbench_add_module(planners parkbench_env_lib parkbench_score_lib parkbench_core_lib)
# Planning with a learned policy (include/parkbench/learned/): the RL planner, its safety shield
# and goal shot, and the policy-guided search.
parkbench_add_module(learned parkbench_planners_lib parkbench_score_lib parkbench_rl_lib
                     parkbench_mpi_lib)
parkbench_add_module(render parkbench_core_lib parkbench_io_lib)
# Procedural scenes, each proven solvable by Hybrid A* and judged by score.
parkbench_add_module(generator parkbench_score_lib parkbench_planners_lib
                     parkbench_io_lib parkbench_mpi_lib)
# Evaluation (include/parkbench/eval/): the planner registry (the lowest module that sees every
# planner and its JSON config), runs over folders, reports, and the suites of generated and
# recorded sets.
parkbench_add_module(eval parkbench_score_lib parkbench_planners_lib
                     parkbench_learned_lib parkbench_render_lib parkbench_generator_lib parkbench_io_lib
                     spdlog::spdlog)

# The training pipeline of parkbench_train (docs/generalist.md): scenes, the primitive A*
# expert's demonstrations, cloning, DAgger rounds.
parkbench_add_module(train parkbench_generator_lib parkbench_planners_lib
                     parkbench_learned_lib parkbench_rl_lib)
# CartPole and Acrobot: PPO checked against the RL Zoo's published results (docs/ppo_check.md).
parkbench_add_module(classic_control parkbench_rl_lib parkbench_env_lib)
# From a path to a drive (include/parkbench/trajectory/, docs/trajectory.md): smoothing, speed
# profiles, time-stamped trajectories, closed-loop tracking judged by the evaluator's check.
parkbench_add_module(trajectory parkbench_eval_lib parkbench_render_lib parkbench_io_lib)

parkbench_check_module_includes()

# OMPL (optional, Debian libompl-dev): the ompl_* planners of the registry (planners/ompl_planner.hpp).
find_package(ompl QUIET)
option(PARKBENCH_WITH_OMPL "Build the OMPL planners (needs OMPL, e.g. Debian libompl-dev)" ${OMPL_FOUND})
if(PARKBENCH_WITH_OMPL)
  if(NOT OMPL_FOUND)
    message(FATAL_ERROR "PARKBENCH_WITH_OMPL=ON but OMPL was not found (Debian: apt-get install libompl-dev)")
  endif()
  # Only OMPL's own include folder, as SYSTEM: its config also lists /usr/include.
  target_include_directories(parkbench_planners_lib SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
  # libompl.so alone: it brings its own Boost and ODE libraries, whose -dev packages (listed in
  # OMPL_LIBRARIES) Debian's libompl-dev does not pull in.
  list(GET OMPL_LIBRARIES 0 PARKBENCH_OMPL_LIBRARY)
  target_link_libraries(parkbench_planners_lib PRIVATE ${PARKBENCH_OMPL_LIBRARY})
  target_compile_definitions(parkbench_planners_lib PRIVATE PARKBENCH_HAVE_OMPL=1)
  message(STATUS "parkbench: OMPL ${OMPL_VERSION} found, ompl_* planners enabled")
endif()

# The provenance of every --json report and --version (src/eval/report.cpp): the version and the
# commit at configure time, on that one file alone, so that a new commit recompiles only it.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse HEAD
                OUTPUT_VARIABLE PARKBENCH_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR NOT PARKBENCH_GIT_COMMIT)
  set(PARKBENCH_GIT_COMMIT "unknown")
endif()
set_property(SOURCE src/eval/report.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  PARKBENCH_VERSION_TEXT="${PROJECT_VERSION}" PARKBENCH_GIT_COMMIT="${PARKBENCH_GIT_COMMIT}")

add_library(parkbench INTERFACE)
target_link_libraries(parkbench INTERFACE ${PARKBENCH_MODULES})
set_target_properties(parkbench PROPERTIES EXPORT_NAME parkbench)
add_library(parkbench::parkbench ALIAS parkbench)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(PARKBENCH_SOURCE_SCENARIOS ${PROJECT_SOURCE_DIR}/scenarios)

if(PARKBENCH_BUILD_TOOLS)
  add_subdirectory(src/tools)
endif()
if(PARKBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PARKBENCH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PARKBENCH_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(PARKBENCH_PYTHON)
  add_subdirectory(python)
endif()
if(PARKBENCH_FUZZ)
  add_subdirectory(fuzz)
endif()

# Install and package config, so that another project can find_package(parkbench).
include(CMakePackageConfigHelpers)
install(DIRECTORY include/parkbench DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY configs/suites/ DESTINATION ${CMAKE_INSTALL_DATADIR}/parkbench/suites)
install(TARGETS parkbench ${PARKBENCH_MODULES} parkbench_warnings EXPORT parkbench-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT parkbench-targets NAMESPACE parkbench::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/parkbench)
configure_package_config_file(src/cmake/parkbench-config.cmake.in
  ${PROJECT_BINARY_DIR}/parkbench-config.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/parkbench)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/parkbench-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/parkbench-config.cmake
              ${PROJECT_BINARY_DIR}/parkbench-config-version.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/parkbench)
