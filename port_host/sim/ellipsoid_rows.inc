// The ellipsoid's row code, included by object_raster.cpp once per instruction set it
// dispatches to (portable; AVX2 on x86-64 with GCC, under #pragma GCC target: four roots a
// vector instead of two). The same IEEE operations in every copy, without contraction
// (-ffp-contract=off; the AVX2 target has no FMA): the same depths, bit for bit.

// Columns [u_lo, u_hi] of one row of an ellipsoid, branch-free (the loop vectorises): as
// intersect_ellipsoid, the smaller root above t_min, else the larger one, else no hit (+inf,
// which no z-test passes: a pixel at +inf is labelled -1). The products and sums in Eigen's
// order for Vec3 (squaredNorm and dot from the left), so the depths are those of the
// per-pixel reference, bit for bit, before z_test()'s rounding to float.
void ellipsoid_row(const Vec3& s_row, const Vec3& s1, const Vec3& o, double c, std::int16_t id,
                   const double* ray_a, int u_lo, int u_hi, float* __restrict depth,
                   std::int16_t* __restrict label) {
  const double sx = s_row.x(), sy = s_row.y(), sz = s_row.z();
  const double ax = s1.x(), ay = s1.y(), az = s1.z();
  const double ox = o.x(), oy = o.y(), oz = o.z();
  // In pieces: the roots in double into a buffer, then the float z-test (each loop in one
  // element width vectorises; mixed in one loop it does not).
  constexpr int kPiece = 64;
  double roots[kPiece];
  for (int u0 = u_lo; u0 <= u_hi; u0 += kPiece) {
    const int n = std::min(kPiece, u_hi - u0 + 1);
    const double* __restrict a_row = ray_a + u0;
    for (int k = 0; k < n; ++k) {
      const double a = a_row[k];
      const double dx = sx + a * ax, dy = sy + a * ay, dz = sz + a * az;
      const double qa = dx * dx + dy * dy + dz * dz;
      const double qb = 2.0 * (ox * dx + oy * dy + oz * dz);
      const double disc = qb * qb - 4.0 * qa * c;
      const double sq = std::sqrt(disc >= 0.0 ? disc : 0.0);
      const double t1 = (-qb - sq) / (2.0 * qa), t2 = (-qb + sq) / (2.0 * qa);
      const double t2_hit = t2 > kNearestHitM ? t2 : kNoHit;
      const double t_root = t1 > kNearestHitM ? t1 : t2_hit;
      roots[k] = disc < 0.0 ? kNoHit : t_root;
    }
    float* __restrict d_row = depth + u0;
    std::int16_t* __restrict l_row = label + u0;
    for (int k = 0; k < n; ++k) {
      const float t = static_cast<float>(roots[k]);  // z_test()'s rounding and comparison
      const float d = d_row[k];
      const std::int16_t l = l_row[k];
      const bool nearer = (t < d) | ((t == d) & (id < l));  // no short circuit: no branch
      d_row[k] = nearer ? t : d;
      l_row[k] = nearer ? id : l;
    }
  }
}

