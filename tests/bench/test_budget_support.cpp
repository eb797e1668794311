#include <catch2/catch.hpp>
#include <fstream>
#include <string>
#include <unistd.h>

#include "budget/budget_config.hpp"
#include "budget/latency_stats.hpp"
#include "dodge/params/yaml_reader.hpp"

using namespace dodge::bench;

TEST_CASE("latency percentiles are nearest-rank: every figure was measured") {
  std::vector<double> samples;
  for (int i = 100; i >= 1; --i) samples.push_back(i * 0.1);  // 0.1 .. 10.0 ms, unsorted
  const LatencyStats s = latency_stats(samples);
  REQUIRE(s.count == 100);
  REQUIRE(s.p50_ms == Approx(5.0));
  REQUIRE(s.p75_ms == Approx(7.5));
  REQUIRE(s.p99_ms == Approx(9.9));
  REQUIRE(s.max_ms == Approx(10.0));
  REQUIRE(s.mean_ms == Approx(5.05));
  const LatencyStats one = latency_stats({3.0});
  REQUIRE(one.p50_ms == 3.0);
  REQUIRE(one.p99_ms == 3.0);
  REQUIRE(latency_stats({}).count == 0);
  REQUIRE(to_json(one).find("\"p99_ms\": 3.0000") != std::string::npos);
}

TEST_CASE("budgets are read strictly from YAML") {
  const std::string path = "/tmp/dodge_budgets_" + std::to_string(getpid()) + ".yaml";
  SECTION("values override the defaults") {
    std::ofstream(path) << "detect_track_p99_ms: 3.5\nmax_mpc_deadline_misses: 2\n";
    const Budgets b = read_budgets(path);
    REQUIRE(b.detect_track_p99_ms == 3.5);
    REQUIRE(b.max_mpc_deadline_misses == 2);
    REQUIRE(b.mpc_p99_ms == 5.0);
  }
  SECTION("a misspelt key is an error naming it") {
    std::ofstream(path) << "mpc_p99: 4\n";
    REQUIRE_THROWS_WITH(read_budgets(path), Catch::Contains("mpc_p99"));
  }
  SECTION("a non-positive budget is an error") {
    std::ofstream(path) << "mpc_p99_ms: 0\n";
    REQUIRE_THROWS_AS(read_budgets(path), dodge::params::YamlError);
  }
  SECTION("the shipped budgets file reads") {
    const char* source = std::getenv("DODGE_SOURCE_DIR");
    REQUIRE(source != nullptr);
    const Budgets b = read_budgets(std::string(source) + "/bench/budget/budgets.yaml");
    REQUIRE(b.detect_track_p99_ms == 2.0);
    REQUIRE(b.mpc_p99_ms == 5.0);
  }
  std::remove(path.c_str());
}
