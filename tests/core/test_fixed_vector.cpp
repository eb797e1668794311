#include <catch2/catch.hpp>

#include "dodge/fixed_vector.hpp"
#include "support/allocation_counter.hpp"

using dodge::FixedVector;

TEST_CASE("FixedVector push is checked against its capacity") {
  FixedVector<int, 3> v;
  REQUIRE(v.empty());
  REQUIRE(v.capacity() == 3);
  REQUIRE(v.push_back(1));
  REQUIRE(v.push_back(2));
  REQUIRE(v.push_back(3));
  REQUIRE(v.full());
  SECTION("a push when full returns false and changes nothing") {
    REQUIRE_FALSE(v.push_back(4));
    REQUIRE(v.size() == 3);
    REQUIRE(v[0] == 1);
    REQUIRE(v[2] == 3);
  }
  SECTION("erase_at keeps the order of the rest") {
    REQUIRE(v.erase_at(0));
    REQUIRE(v.size() == 2);
    REQUIRE(v[0] == 2);
    REQUIRE(v[1] == 3);
    REQUIRE_FALSE(v.erase_at(2));
    REQUIRE_FALSE(v.erase_at(-1));
  }
  SECTION("pop_back, back, clear") {
    REQUIRE(v.back() == 3);
    REQUIRE(v.pop_back());
    REQUIRE(v.back() == 2);
    v.clear();
    REQUIRE(v.empty());
    REQUIRE_FALSE(v.pop_back());
  }
  SECTION("resize within capacity value-initialises new elements") {
    REQUIRE(v.resize(1));
    REQUIRE(v.resize(3));
    REQUIRE(v[1] == 0);
    REQUIRE(v[2] == 0);
    REQUIRE_FALSE(v.resize(4));
    REQUIRE_FALSE(v.resize(-1));
    REQUIRE(v.size() == 3);
  }
  SECTION("range-for visits the elements in order") {
    int sum = 0, last = 0;
    for (int x : v) {
      REQUIRE(x > last);
      last = x;
      sum += x;
    }
    REQUIRE(sum == 6);
  }
}

TEST_CASE("FixedVector never allocates") {
  struct Item {
    double a[4];
  };
  FixedVector<Item, 64> v;
  int pushed = 0;
  REQUIRE_NO_ALLOCATIONS({
    for (int i = 0; i < 100; ++i) pushed += v.push_back(Item{{1.0 * i, 0, 0, 0}}) ? 1 : 0;
    v.erase_at(3);
    v.clear();
  });
  REQUIRE(pushed == 64);
}
