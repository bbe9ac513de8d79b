// What a report records of how it was made: SHA-256 against the FIPS 180-4 test vectors and
// against sha256sum at every padding boundary, the plan-time distribution, the table rows of
// folder, suite and sweep reports, and the machine and date helpers.
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/eval/report.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace trust_report {

parkbench::eval::CaseResult trust_case(const std::string& name, bool success, double time_s) {
  parkbench::eval::CaseResult c;
  c.scenario = name;
  c.metrics.success = success;
  c.metrics.time_s = time_s;
  return c;
}

//! A report's summary keys, as JSON members to splice into an object: n cases, `successes` of them.
std::string trust_summary(int n, int successes) {
  return "\"n\": " + std::to_string(n) + ", \"successes\": " + std::to_string(successes) +
         ", \"success_rate\": " + std::to_string(static_cast<double>(successes) / n) +
         R"(, "mean_time_s": 0.1, "mean_distance_m": 3, "mean_pivots": 1)";
}

}  // namespace trust_report

using namespace trust_report;

TEST_CASE("sha256_hex gives the FIPS 180-4 test vectors", "[trust][sha256]") {
  using parkbench::eval::sha256_hex;
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // 56 bytes: the length no longer fits the first padding block.
  CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklm"
                   "nopqklmnopqrlmnopqrsmnopqrstnopqrstu") ==
        "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  CHECK(sha256_hex(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("sha256_hex agrees with sha256sum around every block boundary", "[trust][sha256]") {
  if (parkbench::test::run_command("command -v sha256sum").code != 0) {
    WARN("sha256sum not installed; skipping");
    return;
  }
  const parkbench::test::TempDir dir("trust_sha256");
  std::string text;
  for (int n = 0; n <= 130; ++n) {
    if ((n > 8 && n < 52) || (n > 70 && n < 116)) {  // the boundaries: 55/56, 63/64, 119/120, 128
      text += static_cast<char>('a' + n % 26);
      continue;
    }
    const fs::path file = dir.write("m.bin", text);
    const auto run = parkbench::test::run_command("sha256sum '" + file.string() + "'");
    REQUIRE(run.code == 0);
    INFO(n << " bytes");
    CHECK(parkbench::eval::sha256_hex(text) == run.output.substr(0, 64));
    text += static_cast<char>(n % 7 == 0 ? 0x80 + n : 'a' + n % 26);  // high bytes too
  }
}

TEST_CASE("time_distribution: median, nearest-rank p90 and max over the successes",
          "[trust][report]") {
  parkbench::eval::EvalReport r;
  CHECK(parkbench::eval::time_distribution(r).max_s == 0.0);  // no success: all 0, as the means
  for (int i = 1; i <= 10; ++i) r.cases.push_back(trust_case("s" + std::to_string(i), true, i));
  r.cases.push_back(trust_case("failed", false, 99.0));  // a failure's time is not counted
  const auto d = parkbench::eval::time_distribution(r);
  CHECK(d.median_s == 5.5);
  CHECK(d.p90_s == 9.0);
  CHECK(d.max_s == 10.0);
  r.cases.resize(3);  // 1, 2, 3
  CHECK(parkbench::eval::time_distribution(r).median_s == 2.0);
  CHECK(parkbench::eval::time_distribution(r).p90_s == 3.0);
  const nlohmann::json j = nlohmann::json::parse(parkbench::eval::report_to_json(r));
  CHECK(j.at("median_time_s") == 2.0);
  CHECK(j.at("p90_time_s") == 3.0);
  CHECK(j.at("max_time_s") == 3.0);
  CHECK(j.contains("mean_time_s"));  // the paper's mean stays
}

TEST_CASE("load_table_rows names rows by planner, preset and policy in every kind of report",
          "[trust][report]") {
  const parkbench::test::TempDir dir("trust_table_rows");
  const std::string summary = trust_summary(2, 1);
  const std::string policy_a =
      R"({"planner": {"name": "rl", "preset": "retry", "settings": {},
          "policy": {"file": "a/policy.pbck", "sha256": "1a2b3c4d5e6f"}}})";
  const std::string policy_b =
      R"({"planner": {"name": "rl", "preset": "retry", "settings": {},
          "policy": {"file": "b/other.pbck", "sha256": "99887766aa"}}})";
  const fs::path a = dir.write("a.json", R"js({"planner": "rl", "label": "rl (retry)", )js" +
                                             summary + R"(, "provenance": )" + policy_a + "}");
  const fs::path b = dir.write("b.json", R"js({"planner": "rl", "label": "rl (retry)", )js" +
                                             summary + R"(, "provenance": )" + policy_b + "}");
  const auto ra = parkbench::eval::load_table_rows(a), rb = parkbench::eval::load_table_rows(b);
  REQUIRE(ra.size() == 1);
  CHECK(ra[0].method == "rl (retry) [policy policy.pbck 1a2b3c4d]");
  CHECK(rb[0].method == "rl (retry) [policy other.pbck 99887766]");
  CHECK(ra[0].summary.success_rate == 0.5);
  // A label the user gave stays as given.
  const fs::path given = dir.write("given.json", R"({"planner": "rl", "label": "PPO", )" + summary +
                                                     R"(, "provenance": )" + policy_a + "}");
  CHECK(parkbench::eval::load_table_rows(given)[0].method == "PPO");
  // A report without provenance (written before it existed) reads as before.
  const fs::path old = dir.write("old.json", R"({"planner": "hybrid_astar", )" + summary + "}");
  CHECK(parkbench::eval::load_table_rows(old)[0].method == "hybrid_astar");

  const fs::path suite = dir.write(
      "suite.json", R"({"suite": "s", "planner": "hybrid_astar", "label": "hybrid_astar",
      "sets": [{"name": "one", )" +
                        summary + R"(}, {"name": "two", )" + summary + R"(}], "skipped": []})");
  const auto rs = parkbench::eval::load_table_rows(suite);
  REQUIRE(rs.size() == 2);
  CHECK(rs[0].method == "hybrid_astar: one");
  CHECK(rs[1].method == "hybrid_astar: two");

  const fs::path sweep =
      dir.write("sweep.json", R"({"sweep": "w.json", "planner": "hybrid_astar", "runs": [
      {"planner": "hybrid_astar", "label": "fine", "perturbation": "noise", )" +
                                  summary + R"(}]})");
  const auto rw = parkbench::eval::load_table_rows(sweep);
  REQUIRE(rw.size() == 1);
  CHECK(rw[0].method == "noise / fine");

  const fs::path broken = dir.write("broken.json", R"({"sets": [{"name": "x"}]})");
  CHECK_THROWS_WITH(parkbench::eval::load_table_rows(broken),
                    Catch::Contains("broken.json: sets/0: 'n' is missing"));
}

TEST_CASE("load_table_rows: a --track report fills the Tracked column of the paper's table",
          "[trust][report]") {
  const parkbench::test::TempDir dir("trust_table_tracked");
  const std::string summary = trust_summary(4, 4);
  const fs::path tracked =
      dir.write("tracked.json",
                R"({"planner": "hybrid_astar", )" + summary +
                    R"(, "track": {"tracked": 3, "planned": 4, "max_lateral_error_m": 0.0421}})");
  const fs::path plain = dir.write("plain.json", R"({"planner": "rl", )" + summary + "}");
  std::vector<parkbench::eval::TableRow> rows = parkbench::eval::load_table_rows(tracked);
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].tracked == "3/4 (75.0 %), 0.042 m");
  rows.push_back(parkbench::eval::load_table_rows(plain)[0]);
  CHECK(rows[1].tracked.empty());
  const std::string table = parkbench::eval::format_table(rows);
  CHECK_THAT(table, Catch::Contains("| Pivots | Tracked |"));
  CHECK_THAT(table, Catch::Contains("| 3/4 (75.0 %), 0.042 m |"));
  CHECK_THAT(table, Catch::Contains("| - |"));  // the row without tracking
  const fs::path broken =
      dir.write("broken_track.json",
                R"({"planner": "hybrid_astar", )" + summary + R"(, "track": {"tracked": 3}})");
  CHECK_THROWS_WITH(parkbench::eval::load_table_rows(broken),
                    Catch::Contains("broken_track.json: track:"));
}

TEST_CASE("The machine, date and version helpers give plausible values", "[trust][report]") {
  CHECK(parkbench::eval::cpu_cores() >= 1);
  CHECK(!parkbench::eval::cpu_model().empty());
  const std::string now = parkbench::eval::utc_now();
  REQUIRE(now.size() == 20);
  CHECK(now[4] == '-');
  CHECK(now[10] == 'T');
  CHECK(now.back() == 'Z');
  CHECK(std::string(parkbench::eval::parkbench_version()) == "0.1.0");
  const std::string commit = parkbench::eval::parkbench_git_commit();
  CHECK((commit == "unknown" || commit.size() == 40));
}
