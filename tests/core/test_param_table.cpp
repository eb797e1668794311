#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "dodge/pipeline/pipeline.hpp"

using namespace dodge;
using param::ge;
using param::gt;
using param::kInf;
using param::le;
using param::lt;

namespace {
constexpr double kNotANumber = std::numeric_limits<double>::quiet_NaN();

// Sets the target-th number parameter it meets (sections included, in table order) to a value
// outside its declared range, or to NaN; counts them all.
class Spoiler {
 public:
  enum class Kind { OutOfRange, NaN };
  Spoiler(int target, Kind kind) : target_(target), kind_(kind) {}

  void number(const char* key, double& x, const char*, param::Lower lo, param::Upper hi,
              const char*) {
    if (hit(key)) set(x, kind_ == Kind::NaN ? kNotANumber : outside(lo, hi));
  }
  void number(const char* key, int& x, const char*, param::Lower lo, param::Upper hi,
              const char*) {
    // The next integer beyond a closed end (every integer range has a finite one).
    if (hit(key) && kind_ == Kind::OutOfRange)
      set(x, static_cast<int>(std::isfinite(lo.value) ? lo.value - (lo.inclusive ? 1 : 0)
                                                    : hi.value + (hi.inclusive ? 1 : 0)));
  }
  void number(const char* key, Vec3& x, const char*, param::Lower lo, param::Upper hi,
              const char*) {
    if (hit(key)) set(x.y(), kind_ == Kind::NaN ? kNotANumber : outside(lo, hi));
  }
  template <class T>
  void derived(const char* key, T& x, const char* unit, param::Lower lo, param::Upper hi,
               const char*, const char* purpose) {
    number(key, x, unit, lo, hi, purpose);
  }
  void flag(const char*, bool&, const char*) {}
  template <class E, std::size_t N>
  void choice(const char* key, E& x, const param::EnumName<E> (&)[N], const char*) {
    if (hit(key)) set(x, static_cast<E>(200));
  }
  template <class S> void section(const char*, S& s, const char*) { visit_params(*this, s); }

  int count() const { return seen_; }
  const std::string& key() const { return key_; }
  bool changed() const { return changed_; }

 private:
  bool hit(const char* key) {
    const bool is_target = seen_++ == target_;
    if (is_target) key_ = key;
    return is_target;
  }
  template <class T, class V> void set(T& field, V value) {
    field = static_cast<T>(value);
    changed_ = true;
  }
  // The nearest value outside the range: its open end, or just beyond its closed end.
  static double outside(param::Lower lo, param::Upper hi) {
    if (std::isfinite(lo.value)) return lo.inclusive ? std::nextafter(lo.value, -kInf) : lo.value;
    if (std::isfinite(hi.value)) return hi.inclusive ? std::nextafter(hi.value, kInf) : hi.value;
    return lo.inclusive ? kNotANumber : -kInf;  // any finite: -inf; any at all: only NaN is outside
  }
  int target_;
  Kind kind_;
  int seen_ = 0;
  bool changed_ = false;
  std::string key_;
};

template <class P> int number_of_parameters() {
  P p;
  Spoiler count(-1, Spoiler::Kind::NaN);
  visit_params(count, p);
  return count.count();
}

// Every parameter of P, set outside its declared range (or NaN), makes validate() refuse P.
template <class P, class Validate> void check_every_range(Validate validate_params) {
  const int n = number_of_parameters<P>();
  REQUIRE(n > 0);
  REQUIRE(validate_params(P{}) == Status::Ok);
  for (int i = 0; i < n; ++i) {
    for (Spoiler::Kind kind : {Spoiler::Kind::OutOfRange, Spoiler::Kind::NaN}) {
      P p;
      Spoiler spoil(i, kind);
      visit_params(spoil, p);
      INFO("parameter " << spoil.key() << (kind == Spoiler::Kind::NaN ? " = NaN" : " out of range"));
      if (kind == Spoiler::Kind::NaN && !spoil.changed()) continue;  // an integer has no NaN
      REQUIRE(spoil.changed());
      CHECK(validate_params(p) == Status::InvalidInput);
    }
  }
}
}  // namespace

TEST_CASE("declared ranges: open and closed ends, NaN never, infinity only where closed") {
  CHECK(param::in_range(0.0, ge(0.0), lt(1.0)));
  CHECK_FALSE(param::in_range(0.0, gt(0.0), lt(1.0)));
  CHECK_FALSE(param::in_range(1.0, gt(0.0), lt(1.0)));
  CHECK(param::in_range(1.0, gt(0.0), le(1.0)));
  CHECK_FALSE(param::in_range(kNotANumber, ge(-kInf), le(kInf)));
  CHECK_FALSE(param::in_range(kInf, gt(0.0), lt(kInf)));
  CHECK(param::in_range(kInf, gt(0.0), le(kInf)));
  CHECK(param::in_range(-kInf, ge(-kInf), le(kInf)));
  CHECK(param::in_range(Vec3(-kInf, 0.0, 2.0), ge(-kInf), le(kInf)));
  CHECK_FALSE(param::in_range(Vec3(0.0, kNotANumber, 2.0), ge(-kInf), le(kInf)));
  CHECK(param::in_range(32, ge(1), le(32)));
  CHECK_FALSE(param::in_range(33, ge(1), le(32)));
}

TEST_CASE("every parameter outside its declared range is refused by its validate()") {
  SECTION("detector") { check_every_range<DetectorParams>([](const auto& p) { return validate(p); }); }
  SECTION("tracker") { check_every_range<TrackerParams>([](const auto& p) { return validate(p); }); }
  SECTION("static map") { check_every_range<StaticMapParams>([](const auto& p) { return validate(p); }); }
  SECTION("route") { check_every_range<RouteParams>([](const auto& p) { return validate(p); }); }
  SECTION("mpc") { check_every_range<plan::MpcParams>([](const auto& p) { return plan::validate(p); }); }
  SECTION("camera") { check_every_range<SensorModel>([](const auto& p) { return validate(p); }); }
}

TEST_CASE("the pipeline derives the components' range and FOV from its camera") {
  PipelineParams p;
  p.camera.min_range_m = 0.5;
  p.camera.max_range_m = 4.0;
  p.camera.width = 640;
  p.camera.cx = 319.5;
  p.detector.far_m = 9.0;         // derived fields: whatever they hold is replaced
  p.tracker.fov_max_range_m = 9.0;
  p.mpc.fov.range_m = 9.0;
  const PipelineParams d = with_sensor(p);
  CHECK(d.detector.near_m == 0.5);
  CHECK(d.detector.far_m == 4.0);
  CHECK(d.tracker.fov_min_range_m == 0.5);
  CHECK(d.tracker.fov_max_range_m == 4.0);
  CHECK(d.mpc.fov.range_m == 4.0);
  CHECK(d.mpc.fov.half_angle_horizontal_rad == Approx(std::atan(320.0 / p.camera.fx)));
  CHECK(validate(p) == Status::Ok);
  p.camera.max_range_m = 0.4;  // below min_range_m
  CHECK(validate(p) == Status::InvalidInput);
}

TEST_CASE("the default sensor model is the pipeline's former D435 camera") {
  const SensorModel s;
  CHECK(s.fx == 424.0 / 0.9490);
  CHECK(s.fy == 240.0 / 0.5543);
  CHECK(s.width == 848);
  CHECK(s.height == 480);
  const PipelineParams d = with_sensor(PipelineParams{});
  CHECK(d.detector.near_m == DetectorParams{}.near_m);
  CHECK(d.detector.far_m == DetectorParams{}.far_m);
  CHECK(d.tracker.fov_max_range_m == TrackerParams{}.fov_max_range_m);
  CHECK(d.mpc.fov.range_m == plan::FovParams{}.range_m);
}
