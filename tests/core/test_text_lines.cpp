// for_each_line: the numbers that a line-based reader's errors cite.
#include <catch2/catch.hpp>
#include <string>
#include <utility>
#include <vector>

#include "parkbench/core/text_lines.hpp"

using namespace parkbench;

TEST_CASE("for_each_line skips empty lines but counts them", "[text_lines]") {
  std::vector<std::pair<int, std::string>> seen;
  for_each_line("a b\n\nc\n\n\nlast",
                [&](int number, const std::string& line) { seen.emplace_back(number, line); });
  const std::vector<std::pair<int, std::string>> expected{{1, "a b"}, {3, "c"}, {6, "last"}};
  CHECK(seen == expected);
  int calls = 0;
  for_each_line("", [&](int, const std::string&) { ++calls; });
  for_each_line("\n\n", [&](int, const std::string&) { ++calls; });
  CHECK(calls == 0);
}
