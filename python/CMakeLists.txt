# Python bindings (-DPARKBENCH_PYTHON=ON, docs/python.md): the extension module parkbench._core
# (pybind11) and the package python/parkbench/, assembled in BUILD/python/parkbench so that
# PYTHONPATH=BUILD/python imports it; `cmake --install BUILD --component python` installs it.
if(PARKBENCH_SANITIZE)
  message(FATAL_ERROR "PARKBENCH_PYTHON and PARKBENCH_SANITIZE do not mix: an ASan-built "
                      "extension only loads into a python started with LD_PRELOAD=libasan")
endif()

# The Debian interpreter, whose python3-numpy and python3-pytest the tests use; without this a
# pyenv or venv python earlier on PATH would be found. -DPython_EXECUTABLE=... picks another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the bindings")
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(package_dir ${PROJECT_BINARY_DIR}/python/parkbench)
file(GLOB binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(parkbench_python MODULE ${binding_sources})
target_link_libraries(parkbench_python PRIVATE parkbench::parkbench parkbench_warnings)
set_target_properties(parkbench_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The pure-Python files and the shipped policy (the "rl" planner's default) next to _core.
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/parkbench/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/parkbench/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/parkbench/py.typed)
set(shipped_policy ${PROJECT_SOURCE_DIR}/models/generalist/policy.pbck)
foreach(file ${package_files})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${package_dir}/${name} COPYONLY)
endforeach()
configure_file(${shipped_policy} ${package_dir}/data/policy.pbck COPYONLY)
# The bundled scenes (scenarios/*.json), the default scenes of the registered env ids.
file(GLOB scene_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.json)
foreach(file ${scene_files})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${package_dir}/data/scenarios/${name} COPYONLY)
endforeach()
file(GLOB suite_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/suites/*.json)
foreach(file ${suite_files})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${package_dir}/data/suites/${name} COPYONLY)
endforeach()

# Relative to the install prefix: /usr/local/lib/python3.X/dist-packages is on Debian's sys.path.
set(PARKBENCH_PYTHON_INSTALL_DIR
    lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
    CACHE STRING "Where `cmake --install` puts the parkbench package (relative: to the prefix)")
install(TARGETS parkbench_python LIBRARY DESTINATION ${PARKBENCH_PYTHON_INSTALL_DIR}/parkbench
        COMPONENT python)
install(FILES ${package_files} DESTINATION ${PARKBENCH_PYTHON_INSTALL_DIR}/parkbench
        COMPONENT python)
install(FILES ${shipped_policy} DESTINATION ${PARKBENCH_PYTHON_INSTALL_DIR}/parkbench/data
        COMPONENT python)
install(FILES ${suite_files} DESTINATION ${PARKBENCH_PYTHON_INSTALL_DIR}/parkbench/data/suites
        COMPONENT python)
install(FILES ${scene_files} DESTINATION ${PARKBENCH_PYTHON_INSTALL_DIR}/parkbench/data/scenarios
        COMPONENT python)

if(PARKBENCH_BUILD_TESTS)
  # One ctest entry per test file, so that ctest -j runs them side by side.
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  set(test_env PYTHONPATH=${PROJECT_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
      PARKBENCH_TEST_SHARED_DIR=${PROJECT_SOURCE_DIR}/../shared/parkbench/rear_in
      PARKBENCH_TEST_SCENARIO_DIR=${PROJECT_SOURCE_DIR}/scenarios
      PARKBENCH_TEST_BIN_DIR=${PROJECT_BINARY_DIR}/bin)
  foreach(test ${python_tests})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${test}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${test_env}" LABELS python)
  endforeach()
  # The examples, short runs (CI runs what ctest runs).
  add_test(NAME python.example_plan_and_plot
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/plan_and_plot.py
                   --out ${PROJECT_BINARY_DIR}/python_example_plan.svg
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME python.example_train_ppo_numpy
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/train_ppo_numpy.py
                   --updates 3
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.example_plan_and_plot python.example_train_ppo_numpy PROPERTIES
                       ENVIRONMENT "${test_env}" LABELS python)
endif()
