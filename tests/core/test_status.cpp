#include <catch2/catch.hpp>
#include <cstring>
#include <set>
#include <string>

#include "dodge/status.hpp"

using dodge::Status;

TEST_CASE("every status has a distinct name") {
  const Status all[] = {Status::Ok,        Status::InvalidInput,     Status::CapacityExceeded,
                        Status::MaxIterations, Status::Infeasible, Status::NumericalFailure,
                        Status::NotReady};
  std::set<std::string> names;
  for (Status s : all) {
    const std::string name = dodge::to_string(s);
    REQUIRE(name != "unknown");
    names.insert(name);
  }
  REQUIRE(names.size() == sizeof(all) / sizeof(all[0]));
  REQUIRE(std::strcmp(dodge::to_string(Status::Ok), "ok") == 0);
  REQUIRE(dodge::ok(Status::Ok));
  REQUIRE_FALSE(dodge::ok(Status::InvalidInput));
}
