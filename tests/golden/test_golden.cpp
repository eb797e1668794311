// The golden regression and the in-process determinism test. Two pipelines run the committed
// recording interleaved, event by event, in one process: their tables must be byte-identical
// (no hidden shared or uninitialised state), and must equal the committed expected tables —
// bit for bit on x86-64, within the documented tolerance on aarch64 (tests/golden/README.md).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "golden/csv_compare.hpp"
#include "golden/golden_run.hpp"

using namespace dodge::golden;

namespace {

std::string source_dir() {
  const char* dir = std::getenv("DODGE_SOURCE_DIR");
  REQUIRE(dir != nullptr);  // ctest sets it (tests/CMakeLists.txt)
  return dir;
}

constexpr const char* kExpectedDir = "tests/golden/data/expected/";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  INFO(path);
  REQUIRE(in.good());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct InterleavedRuns {
  GoldenTables a, b;
};

// Both pipelines alive at once, stepped alternately. Computed once for both test cases.
const InterleavedRuns& interleaved_runs() {
  static const InterleavedRuns runs = [] {
    const Recording rec = load_recording(source_dir() + "/tests/golden/data/input");
    const dodge::Goal goal = default_goal(rec);
    GoldenRun a(rec, goal), b(rec, goal);
    while (!a.done() || !b.done()) {
      if (!a.done()) a.step();
      if (!b.done()) b.step();
    }
    return InterleavedRuns{a.tables(), b.tables()};
  }();
  return runs;
}

Tolerance build_tolerance() {
#if DODGE_GOLDEN_EXACT
  return Tolerance{};
#else
  return Tolerance{false, DODGE_GOLDEN_ABS_TOL, DODGE_GOLDEN_REL_TOL};
#endif
}

}  // namespace

TEST_CASE("determinism: two pipelines interleaved in one process give identical bytes", "[golden]") {
  const InterleavedRuns& runs = interleaved_runs();
  for (std::size_t t = 0; t < kTableNames.size(); ++t) {
    INFO(kTableNames[t]);
    CHECK(runs.a[t] == runs.b[t]);
  }
}

TEST_CASE("golden: the pipeline reproduces the committed outputs of the golden recording", "[golden]") {
  const InterleavedRuns& runs = interleaved_runs();
  const Tolerance tolerance = build_tolerance();
  for (std::size_t t = 0; t < kTableNames.size(); ++t) {
    const std::string name = std::string(kExpectedDir) + kTableNames[t];
    CsvTable expected, actual;
    std::string error;
    INFO(name);
    REQUIRE(parse_csv(read_text(source_dir() + "/" + name), expected, error));
    REQUIRE(parse_csv(runs.a[t], actual, error));
    // A golden file without rows would compare nothing: the recording must exercise every stage.
    CHECK(!expected.rows.empty());
    const std::string key = expected.header.empty() ? "" : expected.header[0];  // frame or step
    const CsvDifference d = compare_csv(name, expected, actual, tolerance, key);
    if (!d.equal)
      FAIL_CHECK(d.message << "\nIf this change of behaviour is intended, run scripts/update-golden "
                              "and explain the change in the commit message.");
  }
}
