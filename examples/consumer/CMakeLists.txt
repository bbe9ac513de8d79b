# A user project that finds an installed parkbench with find_package, as CI checks:
#   cmake --install build --prefix build/install
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=$PWD/build/install
#   cmake --build build/consumer && build/consumer/parkbench_consumer scenarios
cmake_minimum_required(VERSION 3.21)
project(parkbench_consumer LANGUAGES CXX)

find_package(parkbench REQUIRED)

add_executable(parkbench_consumer main.cpp)
target_link_libraries(parkbench_consumer PRIVATE parkbench::parkbench)
