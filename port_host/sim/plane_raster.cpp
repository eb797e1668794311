#include "sim/plane_raster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

// An AVX2 copy of the row code, chosen at run time, on x86-64 with GCC.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define DODGE_SIM_PLANES_AVX2 1
#else
#define DODGE_SIM_PLANES_AVX2 0
#endif

namespace dodge::sim {
namespace {

constexpr int kChunk = 16;   // planes per pass (a pass merges into the previous passes)
constexpr int kBlock = 128;  // columns per first span of a row
constexpr int kMinSpan = 8;  // narrower spans: pixel by pixel
constexpr double kParallel = 1e-12;  // |n . d| below this: the ray runs along the plane
constexpr double kMaxW = 1.0 / kNearestHitM;

// One plane along the current row: n . d = g0 + g1 a, w = (n . d) / o.
struct RowPlane {
  double n0 = 0.0, n1 = 0.0, n2 = 0.0;  // the normal in the camera frame
  double o = 0.0, inv_o = 0.0;
  double w_min = 0.0;                    // |n . d| >= kParallel, as a bound on w
  double g0 = 0.0;                       // n0 + n2 b of the row
  // The per-pixel depth in float (8 lanes a vector): t = o / (g0 + n1 a), each rounded to float.
  float o_f = 0.0f, n1_f = 0.0f, g0_f = 0.0f;
  int id = 0;
};

}  // namespace

// The row code, once per instruction set (plane_raster_rows.inc).
namespace portable {
namespace {
#include "sim/plane_raster_rows.inc"
}  // namespace
}  // namespace portable

#if DODGE_SIM_PLANES_AVX2
#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
namespace {
#include "sim/plane_raster_rows.inc"
}  // namespace
}  // namespace avx2
#pragma GCC pop_options
#endif

void raster_planes(const Scene& scene, const RasterTarget& target, SimdKernel kernel) {
  RowPlane chunk[kChunk];
  int n = 0;
  bool first = true;  // the first pass writes every pixel (no separate clearing pass)
  [[maybe_unused]] const bool wide = use_avx2(kernel);  // eight divisions a vector
  auto pass = [&] {
#if DODGE_SIM_PLANES_AVX2
    if (wide) {
      (first ? avx2::raster_chunk_first : avx2::raster_chunk_merge)(chunk, n, target);
      first = false;
      n = 0;
      return;
    }
#endif
    (first ? portable::raster_chunk_first : portable::raster_chunk_merge)(chunk, n, target);
    first = false;
    n = 0;
  };
  for (int id = 0; id < scene.size(); ++id) {
    const Primitive& prim = scene.primitive(id);
    if (prim.kind != PrimitiveKind::Plane) continue;
    const Vec3 n_c = target.r_wb.transpose() * prim.normal;
    const double o = prim.normal.dot(prim.center - target.p_w);
    if (!(std::abs(o) > 0.0) || !std::isfinite(o)) continue;  // the camera on the plane: no hit
    RowPlane& p = chunk[n++];
    p.n0 = n_c.x();
    p.n1 = n_c.y();
    p.n2 = n_c.z();
    p.o = o;
    p.o_f = static_cast<float>(o);
    p.n1_f = static_cast<float>(p.n1);
    p.inv_o = 1.0 / o;
    p.w_min = kParallel * std::abs(p.inv_o);
    p.id = id;
    if (n == kChunk) pass();
  }
  if (n > 0 || first) pass();  // no plane at all: the first pass clears the image
}

}  // namespace dodge::sim
