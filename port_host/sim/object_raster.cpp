#include "sim/object_raster.hpp"

#include <algorithm>
#include <cmath>

#include "sim/ray_intersect.hpp"

// An AVX2 copy of the ellipsoid rows, chosen at run time, on x86-64 with GCC.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define DODGE_SIM_OBJECTS_AVX2 1
#else
#define DODGE_SIM_OBJECTS_AVX2 0
#endif

namespace dodge::sim {
namespace {

constexpr double kMinFrontX = 1e-3;  // a corner nearer the image plane: the whole image
constexpr int kMarginPx = 2;          // rounding of the bounds

struct PixelRect {
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;  // inclusive
};

// Half-extents of the primitive's box in its own frame.
Vec3 half_box(const Primitive& p) {
  switch (p.kind) {
    case PrimitiveKind::Box:
      return 0.5 * p.extents;
    case PrimitiveKind::Ellipsoid:
      return p.extents;
    case PrimitiveKind::Cylinder:
      return Vec3(p.extents.x(), p.extents.y(), 0.5 * p.extents.z());
    case PrimitiveKind::Plane:
      break;
  }
  return Vec3::Zero();
}

// The image rectangle of the projected corners of the object's box (its convex hull contains
// the object's image) when all are in front of the camera; otherwise the whole image.
PixelRect screen_bounds(const Primitive& prim, const Mat3& local_to_w, const RasterTarget& t) {
  const PixelRect whole{0, t.width - 1, 0, t.height - 1};
  const Vec3 h = half_box(prim);
  const Mat3 r_bw = t.r_wb.transpose();
  double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
  Vec3 c[8];
  double max_depth = -1e300;
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
    c[i] = r_bw * (prim.center + local_to_w * corner - t.p_w);
    max_depth = std::max(max_depth, c[i].x());
  }
  // Wholly behind the camera (a walker it has passed): a hit's depth is its t, and no point
  // of the box is deeper than kNearestHitM, so no pixel can show it. Without this, its rows'
  // quadrics (the lines behind the camera meet it) cost a whole image of per-pixel roots.
  if (!(max_depth > kNearestHitM)) return PixelRect{};
  for (int i = 0; i < 8; ++i) {
    if (!(c[i].x() > kMinFrontX)) return whole;
    const double u = t.k.cx - t.k.fx * c[i].y() / c[i].x(), v = t.k.cy - t.k.fy * c[i].z() / c[i].x();
    u_lo = std::min(u_lo, u);
    u_hi = std::max(u_hi, u);
    v_lo = std::min(v_lo, v);
    v_hi = std::max(v_hi, v);
  }
  auto lo = [](double x, int n) {
    return static_cast<int>(std::clamp(std::floor(x) - kMarginPx, 0.0, static_cast<double>(n)));
  };
  auto hi = [](double x, int n) {
    return static_cast<int>(std::clamp(std::ceil(x) + kMarginPx, -1.0, n - 1.0));
  };
  return PixelRect{lo(u_lo, t.width), hi(u_hi, t.width), lo(v_lo, t.height), hi(v_hi, t.height)};
}

// The z-buffer holds float: the hit's depth rounded to float is what is compared and stored.
inline void z_test(double t_exact, int id, std::size_t i, const RasterTarget& target) {
  const float t = static_cast<float>(t_exact);
  if (t < target.depth_m[i] || (t == target.depth_m[i] && id < target.label[i])) {
    target.depth_m[i] = t;
    target.label[i] = static_cast<std::int16_t>(id);
  }
}

// Columns [u_lo, u_hi] of the row whose ray meets the ellipsoid, from the discriminant of
// |o + t ds|^2 = 1 with ds = s_row + a s1 (unit-sphere frame): disc / 4 = q2 a^2 + 2 q1 a + q0.
// Returns false when no column of the row can; leaves the range as is when it is unbounded.
bool ellipsoid_row_span(const Vec3& o, double c, const Vec3& s_row, const Vec3& s1,
                        const CameraIntrinsics& k, int& u_lo, int& u_hi) {
  if (c <= 0.0) return true;  // the camera is inside or on it: every ray
  const double b0 = o.dot(s_row), b1 = o.dot(s1);
  const double q2 = b1 * b1 - c * s1.squaredNorm();
  const double q1 = b0 * b1 - c * s_row.dot(s1);
  const double q0 = b0 * b0 - c * s_row.squaredNorm();
  if (!(q2 < 0.0)) return true;  // an unbounded section: keep the rectangle's row
  double d = q1 * q1 - q2 * q0;
  if (d < 0.0) {
    // Tangent rows: keep one column's worth when only rounding separates them from a hit.
    if (d < -1e-9 * (q1 * q1 + std::abs(q2 * q0))) return false;
    d = 0.0;
  }
  const double sq = std::sqrt(d);
  const double a_min = (-q1 + sq) / q2, a_max = (-q1 - sq) / q2;  // q2 < 0
  // u = cx - fx a: the largest a is the leftmost column.
  const double lo = std::floor(k.cx - k.fx * a_max) - kMarginPx;
  const double hi = std::ceil(k.cx - k.fx * a_min) + kMarginPx;
  if (hi < u_lo || lo > u_hi) return false;
  u_lo = static_cast<int>(std::max(static_cast<double>(u_lo), lo));
  u_hi = static_cast<int>(std::min(static_cast<double>(u_hi), hi));
  return true;
}

}  // namespace

// The row code, once per instruction set (ellipsoid_rows.inc).
namespace portable {
namespace {
#include "sim/ellipsoid_rows.inc"
}  // namespace
}  // namespace portable

#if DODGE_SIM_OBJECTS_AVX2
#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
namespace {
#include "sim/ellipsoid_rows.inc"
}  // namespace
}  // namespace avx2
#pragma GCC pop_options
#endif

namespace {

void raster_ellipsoid(const PreparedPrimitive& p, const Mat3& m, int id, const PixelRect& rect,
                      const RasterTarget& target, [[maybe_unused]] bool wide) {
  // Unit-sphere frame: ds = diag(1 / semi-axes) M (1, a, b), o scaled likewise.
  const Mat3 s = p.inv_extents.asDiagonal() * m;
  const Vec3 o = p.origin_local.cwiseProduct(p.inv_extents);
  const double c = o.squaredNorm() - 1.0;
  const Vec3 s0 = s.col(0), s1 = s.col(1), s2 = s.col(2);
  for (int v = rect.v0; v <= rect.v1; ++v) {
    const Vec3 s_row = s0 + target.ray_b[v] * s2;
    int u_lo = rect.u0, u_hi = rect.u1;
    if (!ellipsoid_row_span(o, c, s_row, s1, target.k, u_lo, u_hi)) continue;
    const std::size_t row = static_cast<std::size_t>(v) * target.width;
#if DODGE_SIM_OBJECTS_AVX2
    if (wide) {
      avx2::ellipsoid_row(s_row, s1, o, c, static_cast<std::int16_t>(id), target.ray_a, u_lo,
                          u_hi, target.depth_m + row, target.label + row);
      continue;
    }
#endif
    portable::ellipsoid_row(s_row, s1, o, c, static_cast<std::int16_t>(id), target.ray_a, u_lo,
                            u_hi, target.depth_m + row, target.label + row);
  }
}

void raster_generic(const PreparedPrimitive& p, const Mat3& m, int id, const PixelRect& rect,
                    const RasterTarget& target) {
  const Vec3 m0 = m.col(0), m1 = m.col(1), m2 = m.col(2);
  for (int v = rect.v0; v <= rect.v1; ++v) {
    const Vec3 row_dir = m0 + target.ray_b[v] * m2;
    const std::size_t row = static_cast<std::size_t>(v) * target.width;
    for (int u = rect.u0; u <= rect.u1; ++u) {
      const double t = intersect_in_object_frame(p, row_dir + target.ray_a[u] * m1, kNearestHitM);
      if (t < kNoHit) z_test(t, id, row + u, target);
    }
  }
}

}  // namespace

void raster_object(const Scene& scene, int id, const RasterTarget& target, SimdKernel kernel) {
  const Primitive& prim = scene.primitive(id);
  if (prim.kind == PrimitiveKind::Plane) return;
  const PreparedPrimitive p = prepare(prim, target.p_w);
  PixelRect rect = screen_bounds(prim, p.to_local.transpose(), target);
  rect.v0 = std::max(rect.v0, target.row_begin);
  rect.v1 = std::min(rect.v1, std::min(target.height, target.row_end) - 1);
  if (rect.u0 > rect.u1 || rect.v0 > rect.v1) return;
  const Mat3 m = p.to_local * target.r_wb;
  if (prim.kind == PrimitiveKind::Ellipsoid)
    raster_ellipsoid(p, m, id, rect, target, use_avx2(kernel));
  else
    raster_generic(p, m, id, rect, target);
}

}  // namespace dodge::sim
