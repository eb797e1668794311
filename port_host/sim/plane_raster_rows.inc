// The plane rasteriser's row code, included by plane_raster.cpp once per instruction set it
// dispatches to (portable; AVX2 on x86-64 with GCC, under #pragma GCC target). The same IEEE
// operations in every copy, without contraction (-ffp-contract=off): the same image. Which plane
// is nearest over a span: in double; the pixels' depths: in float (the depth buffer's type).

inline double reciprocal_depth(const RowPlane& p, double a) { return (p.g0 + p.n1 * a) * p.inv_o; }
inline bool valid(const RowPlane& p, double w) { return w >= p.w_min && w < kMaxW; }

// Every plane's w at one column and the nearest valid one (largest w, the lowest id on ties),
// or -1: a span's ends are evaluated once, and its halves reuse them.
struct ColumnPlanes {
  double w[kChunk];
  int nearest;
};

void evaluate(const RowPlane* planes, int n, double a, ColumnPlanes& col) {
  int best = -1;
  double best_w = 0.0;
  for (int k = 0; k < n; ++k) {
    const double w = reciprocal_depth(planes[k], a);
    col.w[k] = w;
    if (valid(planes[k], w) && (best < 0 || w > best_w)) {
      best = k;
      best_w = w;
    }
  }
  col.nearest = best;
}

// Invalid at both ends of a span, on the same side: invalid at every column between, as the
// computed w of each plane is monotone along a row (ray_a is, and each rounded operation of
// reciprocal_depth keeps the order).
inline bool invalid_throughout(const RowPlane& p, double w0, double w1) {
  return (w0 < p.w_min && w1 < p.w_min) || (w0 >= kMaxW && w1 >= kMaxW);
}

// True when plane c (none: c < 0), nearest at both ends, is nearest at every column between:
// every other plane is below it at both ends, or invalid at both ends on the same side.
bool nearest_throughout(const RowPlane* planes, int n, int c, const ColumnPlanes& e0,
                        const ColumnPlanes& e1) {
  const double wc0 = c >= 0 ? e0.w[c] : 0.0;
  const double wc1 = c >= 0 ? e1.w[c] : 0.0;
  for (int j = 0; j < n; ++j) {
    if (j == c) continue;
    const double w0 = e0.w[j], w1 = e1.w[j];
    if (invalid_throughout(planes[j], w0, w1)) continue;
    if (c >= 0 && w0 < wc0 && w1 < wc1) continue;
    return false;
  }
  return true;
}

// The nearest valid plane at column direction a among planes[ids[0..m)] (ascending ids).
int nearest_of(const RowPlane* planes, const int* ids, int m, double a) {
  int best = -1;
  double best_w = 0.0;
  for (int i = 0; i < m; ++i) {
    const int k = ids[i];
    const double w = reciprocal_depth(planes[k], a);
    if (valid(planes[k], w) && (best < 0 || w > best_w)) {
      best = k;
      best_w = w;
    }
  }
  return best;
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

// Columns [u0, u1] of one row (e0, e1: its ends evaluated): filled from one plane when it is
// nearest throughout, else split in halves (the nearest plane changes at a few columns of a
// row), pixel by pixel when small.
template <bool first>
void raster_span(const RowPlane* planes, int n, int u0, int u1, const ColumnPlanes& e0,
                 const ColumnPlanes& e1, const double* ray_a, const float* ray_a_f, float* depth,
                 std::int16_t* label) {
  if (u1 - u0 >= kMinSpan) {
    const int c = e0.nearest;
    if (c == e1.nearest && nearest_throughout(planes, n, c, e0, e1)) {
      if (c < 0) {
        write_none<first>(u0, u1, depth, label);
        return;
      }
      for (int u = u0; u <= u1; ++u) write<first>(planes[c], ray_a_f[u], u, depth, label);
      return;
    }
    const int mid = u0 + (u1 - u0) / 2;
    ColumnPlanes left_end, right_start;
    evaluate(planes, n, ray_a[mid], left_end);
    evaluate(planes, n, ray_a[mid + 1], right_start);
    raster_span<first>(planes, n, u0, mid, e0, left_end, ray_a, ray_a_f, depth, label);
    raster_span<first>(planes, n, mid + 1, u1, right_start, e1, ray_a, ray_a_f, depth, label);
    return;
  }
  // Pixel by pixel, among the planes that can be valid here: the others are invalid at every
  // column of the span (invalid_throughout), which nearest() skips anyway.
  int ids[kChunk];
  int m = 0;
  for (int k = 0; k < n; ++k)
    if (!invalid_throughout(planes[k], e0.w[k], e1.w[k])) ids[m++] = k;
  for (int u = u0; u <= u1; ++u) {
    const int c = u == u0 ? e0.nearest : (u == u1 ? e1.nearest : nearest_of(planes, ids, m, ray_a[u]));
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
    for (int u0 = 0; u0 < w; u0 += kBlock) {
      const int u1 = std::min(u0 + kBlock, w) - 1;
      ColumnPlanes e0, e1;
      evaluate(planes, n, target.ray_a[u0], e0);
      evaluate(planes, n, target.ray_a[u1], e1);
      raster_span<first>(planes, n, u0, u1, e0, e1, target.ray_a, target.ray_a_f, depth, label);
    }
  }
}


// The chunk's passes, as the dispatcher calls them.
void raster_chunk_first(const RowPlane* chunk, int n, const RasterTarget& target) {
  raster_chunk<true>(chunk, n, target);
}
void raster_chunk_merge(const RowPlane* chunk, int n, const RasterTarget& target) {
  raster_chunk<false>(chunk, n, target);
}
