// The name tables of enums (core/field_table.hpp's Choice): each enum's names are written once,
// in its table, and to_string, the *_from_string parsers and validate() all read that table.
#include <catch2/catch.hpp>
#include <string>

#include "parkbench/core/error.hpp"
#include "parkbench/core/field_table.hpp"
#include "parkbench/core/plan_result.hpp"

using namespace parkbench;

namespace {

enum class Fruit { Apple, Pear, Plum, Quince };
// Quince left out on purpose: a value of the enum that the table lacks.
constexpr config::Choice<Fruit> kFruitNames[] = {
    {"apple", Fruit::Apple}, {"pear", Fruit::Pear}, {"plum", Fruit::Plum}};

}  // namespace

TEST_CASE("value_of finds every name of a table, name_of gives it back", "[field_table]") {
  for (const config::Choice<Fruit>& c : kFruitNames) {
    CHECK(config::value_of(c.name, kFruitNames, "fruit") == c.value);
    CHECK(std::string(config::name_of(c.value, kFruitNames)) == c.name);
  }
  for (const config::Choice<PlanStatus>& c : kPlanStatusNames) {
    CHECK(config::value_of(c.name, kPlanStatusNames, "status") == c.value);
    CHECK(std::string(to_string(c.value)) == c.name);
  }
  CHECK(std::string(config::name_of(Fruit::Quince, kFruitNames)) == "?");
}

TEST_CASE("value_of of an unknown name throws an Error that lists the known names",
          "[field_table]") {
  try {
    config::value_of("kiwi", kFruitNames, "Basket: fruit");
    FAIL("no Error for an unknown name");
  } catch (const Error& e) {
    CHECK(e.message() == "Basket: fruit = 'kiwi' is unknown (known: apple, pear, plum)");
  }
  // Names are matched exactly: no case folding, no prefixes.
  CHECK_THROWS_AS(config::value_of("Apple", kFruitNames, "fruit"), Error);
  CHECK_THROWS_AS(config::value_of("appl", kFruitNames, "fruit"), Error);
  CHECK_THROWS_AS(config::value_of("", kFruitNames, "fruit"), Error);
}

TEST_CASE("is_named tells the values of a table from the others", "[field_table]") {
  for (const config::Choice<Fruit>& c : kFruitNames) CHECK(config::is_named(c.value, kFruitNames));
  CHECK_FALSE(config::is_named(Fruit::Quince, kFruitNames));
  CHECK_FALSE(config::is_named(static_cast<Fruit>(17), kFruitNames));
  CHECK(config::is_named(PlanStatus::InvalidInput, kPlanStatusNames));
  CHECK_FALSE(config::is_named(static_cast<PlanStatus>(-1), kPlanStatusNames));
}
