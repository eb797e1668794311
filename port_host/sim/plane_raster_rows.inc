// The plane rasteriser's row code, included by plane_raster.cpp once per instruction set it
// dispatches to (portable; AVX2 on x86-64 with GCC, under #pragma GCC target). The same IEEE
// operations in every copy, without contraction (-ffp-contract=off): the same image. Which plane
// is nearest over a span: in double; the pixels' depths: in float (the depth buffer's type).

inline double reciprocal_depth(const RowPlane& p, double a) { return (p.g0 + p.n1 * a) * p.inv_o; }
inline bool valid(const RowPlane& p, double w) { return w >= p.w_min && w < kMaxW; }

// The nearest valid plane at column direction a (largest w, the lowest id on ties), or -1.
int nearest(const RowPlane* planes, int n, double a) {
  int best = -1;
  double best_w = 0.0;
  for (int k = 0; k < n; ++k) {
    const double w = reciprocal_depth(planes[k], a);
    if (valid(planes[k], w) && (best < 0 || w > best_w)) {
      best = k;
      best_w = w;
    }
  }
  return best;
}

// True when plane c (none: c < 0), nearest at both a0 and a1, is nearest at every column
// between: every other plane is below it at both ends, or invalid at both ends on the same side.
bool nearest_throughout(const RowPlane* planes, int n, int c, double a0, double a1) {
  const double wc0 = c >= 0 ? reciprocal_depth(planes[c], a0) : 0.0;
  const double wc1 = c >= 0 ? reciprocal_depth(planes[c], a1) : 0.0;
  for (int j = 0; j < n; ++j) {
    if (j == c) continue;
    const RowPlane& p = planes[j];
    const double w0 = reciprocal_depth(p, a0), w1 = reciprocal_depth(p, a1);
    if ((w0 < p.w_min && w1 < p.w_min) || (w0 >= kMaxW && w1 >= kMaxW)) continue;
    if (c >= 0 && w0 < wc0 && w1 < wc1) continue;
    return false;
  }
  return true;
}

// The first pass over a row (first = true) writes every pixel, later passes merge.
template <bool first>
inline void write(const RowPlane& p, float a, int u, float* depth, std::int16_t* label) {
  const float t = p.o_f / (p.g0_f + p.n1_f * a);
  if (first || t < depth[u]) {
    depth[u] = t;
    label[u] = static_cast<std::int16_t>(p.id);
  }
}

template <bool first>
inline void write_none(int u0, int u1, float* depth, std::int16_t* label) {
  if (!first) return;
  std::fill(depth + u0, depth + u1 + 1, std::numeric_limits<float>::infinity());
  std::fill(label + u0, label + u1 + 1, std::int16_t{-1});
}

// Columns [u0, u1] of one row: filled from one plane when it is nearest throughout, else split
// in halves (the nearest plane changes at a few columns of a row), pixel by pixel when small.
template <bool first>
void raster_span(const RowPlane* planes, int n, int u0, int u1, const double* ray_a,
                 const float* ray_a_f, float* depth, std::int16_t* label) {
  if (u1 - u0 >= kMinSpan) {
    const double a0 = ray_a[u0], a1 = ray_a[u1];
    const int c = nearest(planes, n, a0);
    if (c == nearest(planes, n, a1) && nearest_throughout(planes, n, c, a0, a1)) {
      if (c < 0) {
        write_none<first>(u0, u1, depth, label);
        return;
      }
      for (int u = u0; u <= u1; ++u) write<first>(planes[c], ray_a_f[u], u, depth, label);
      return;
    }
    const int mid = u0 + (u1 - u0) / 2;
    raster_span<first>(planes, n, u0, mid, ray_a, ray_a_f, depth, label);
    raster_span<first>(planes, n, mid + 1, u1, ray_a, ray_a_f, depth, label);
    return;
  }
  for (int u = u0; u <= u1; ++u) {
    const int c = nearest(planes, n, ray_a[u]);
    if (c >= 0)
      write<first>(planes[c], ray_a_f[u], u, depth, label);
    else
      write_none<first>(u, u, depth, label);
  }
}

template <bool first>
void raster_chunk(const RowPlane* chunk, int n, const RasterTarget& target) {
  RowPlane planes[kChunk];
  std::copy(chunk, chunk + n, planes);
  const int w = target.width;
  const int v_end = std::min(target.height, target.row_end);
  for (int v = std::max(0, target.row_begin); v < v_end; ++v) {
    const double b = target.ray_b[v];
    for (int k = 0; k < n; ++k) {
      planes[k].g0 = planes[k].n0 + planes[k].n2 * b;
      planes[k].g0_f = static_cast<float>(planes[k].g0);
    }
    float* depth = target.depth_m + static_cast<std::size_t>(v) * w;
    std::int16_t* label = target.label + static_cast<std::size_t>(v) * w;
    for (int u0 = 0; u0 < w; u0 += kBlock)
      raster_span<first>(planes, n, u0, std::min(u0 + kBlock, w) - 1, target.ray_a, target.ray_a_f,
                         depth, label);
  }
}


// The chunk's passes, as the dispatcher calls them.
void raster_chunk_first(const RowPlane* chunk, int n, const RasterTarget& target) {
  raster_chunk<true>(chunk, n, target);
}
void raster_chunk_merge(const RowPlane* chunk, int n, const RasterTarget& target) {
  raster_chunk<false>(chunk, n, target);
}
