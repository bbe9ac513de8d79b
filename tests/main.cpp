// Catch2 main for every parkbench test executable: prints the seed of Catch's random generator
// (set with --rng-seed) so a failing randomised test can be replayed exactly.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <iostream>

int main(int argc, char* argv[]) {
  Catch::Session session;
  if (const int rc = session.applyCommandLine(argc, argv); rc != 0) return rc;
  if (session.configData().rngSeed == 0) session.configData().rngSeed = 20261214;
  // Not while CTest lists the tests: catch_discover_tests would take the line for a test name.
  const auto& data = session.configData();
  if (!data.listTests && !data.listTestNamesOnly && !data.listTags && !data.listReporters)
    std::cout << "parkbench tests: rng seed " << data.rngSeed << '\n';
  return session.run();
}
