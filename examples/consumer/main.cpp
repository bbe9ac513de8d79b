// A program outside the parkbench tree: loads every scenario of a folder, builds a collision
// checker for each, and reports whether its start and target poses are free.
#include <cstdio>
#include <exception>

// The umbrella header, so that CI proves every public header compiles outside the tree.
#include <parkbench/parkbench.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: parkbench_consumer SCENARIO_DIR\n");
    return 2;
  }
  try {
    const parkbench::VehicleParams vehicle;
    const auto scenarios = parkbench::load_scenario_dir(argv[1]);
    for (const parkbench::Scenario& s : scenarios) {
      const parkbench::CollisionChecker checker(s, vehicle);
      std::printf("%-24s %4zu segments %5zu points  start %s  target %s\n", s.name.c_str(),
                  checker.num_segments(), checker.num_points(),
                  checker.collides(s.start) ? "COLLIDES" : "free",
                  checker.collides(s.target) ? "COLLIDES" : "free");
    }
    std::printf("%zu scenarios\n", scenarios.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
