// The golden tests' differ must itself find differences, name them, and accept what it should.
#include <catch2/catch.hpp>

#include "golden/csv_compare.hpp"

using namespace dodge::golden;

namespace {
CsvTable table(const std::string& text) {
  CsvTable t;
  std::string error;
  REQUIRE(parse_csv(text, t, error));
  return t;
}
}  // namespace

TEST_CASE("CSV comparison reports the first differing row and field with both values") {
  const CsvTable expected = table("frame,px,label\n0,1.5,static\n1,2.25,dynamic\n2,3,static\n");
  SECTION("identical tables are equal") {
    REQUIRE(compare_csv("tracks", expected, expected, Tolerance{}).equal);
  }
  SECTION("a changed number") {
    const CsvTable actual = table("frame,px,label\n0,1.5,static\n1,2.2500000000000004,dynamic\n2,3,static\n");
    const CsvDifference d = compare_csv("tracks", expected, actual, Tolerance{}, "frame");
    REQUIRE_FALSE(d.equal);
    REQUIRE(d.row == 1);
    REQUIRE(d.column == "px");
    REQUIRE(d.expected == "2.25");
    REQUIRE(d.actual == "2.2500000000000004");
    REQUIRE(d.message == "tracks: row 2 (frame=1), column px: expected 2.25, got 2.2500000000000004");
    SECTION("which a tolerance accepts") {
      REQUIRE(compare_csv("tracks", expected, actual, Tolerance{false, 0.0, 1e-12}).equal);
      REQUIRE_FALSE(compare_csv("tracks", expected, actual, Tolerance{false, 0.0, 1e-17}).equal);
    }
  }
  SECTION("a changed word is never within tolerance") {
    const CsvTable actual = table("frame,px,label\n0,1.5,dynamic\n1,2.25,dynamic\n2,3,static\n");
    const CsvDifference d = compare_csv("tracks", expected, actual, Tolerance{false, 1.0, 1.0});
    REQUIRE_FALSE(d.equal);
    REQUIRE(d.column == "label");
  }
  SECTION("a missing row") {
    const CsvTable actual = table("frame,px,label\n0,1.5,static\n1,2.25,dynamic\n");
    const CsvDifference d = compare_csv("tracks", expected, actual, Tolerance{});
    REQUIRE_FALSE(d.equal);
    REQUIRE(d.message.find("row count") != std::string::npos);
  }
  SECTION("a renamed column") {
    const CsvTable actual = table("frame,pz,label\n0,1.5,static\n1,2.25,dynamic\n2,3,static\n");
    const CsvDifference d = compare_csv("tracks", expected, actual, Tolerance{});
    REQUIRE_FALSE(d.equal);
    REQUIRE(d.column == "px");
    REQUIRE(d.actual == "pz");
  }
}

TEST_CASE("CSV parsing rejects ragged rows, naming the line") {
  CsvTable t;
  std::string error;
  REQUIRE_FALSE(parse_csv("a,b\n1,2\n3\n", t, error));
  REQUIRE(error.find("line 3") != std::string::npos);
  REQUIRE_FALSE(parse_csv("", t, error));
}
