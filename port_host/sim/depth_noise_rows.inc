// The noise's row kernels, included by depth_noise.cpp once per instruction set it dispatches
// to: inside a namespace of their own, with DODGE_NOISE_TARGET on every function (empty for the
// portable build; target("avx2") on x86-64) and DODGE_NOISE_AVX2 set for the AVX2 copy. Integer
// hashing, table lookups and IEEE float arithmetic (the depth buffer's type; double where
// noted) without contraction (-ffp-contract=off) or reassociation: every copy computes the
// same image, bit for bit (tests/sim).

#if DODGE_NOISE_AVX2
// edge_flag() of eight lanes as a bit mask: its operations lane by lane (min(a, b) as
// a < b ? a : b, |a - b| by clearing the sign bit, an ordered >), so the same edges.
DODGE_NOISE_TARGET inline int edge_mask(__m256 a, __m256 b, __m256 ratio) {
  const __m256 lo = _mm256_min_ps(a, b);
  const __m256 diff = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), _mm256_sub_ps(a, b));
  return _mm256_movemask_ps(_mm256_cmp_ps(diff, _mm256_mul_ps(ratio, lo), _CMP_GT_OQ));
}
#endif

// Step v of the edge marking: the edges right of row v's pixels and those between rows v and
// v + 1 mark the band on their far side (rows v - n + 1 .. v + n).
DODGE_NOISE_TARGET void mark_row_edges(const float* depth, int w, int h, int v,
                                       const DepthNoise& noise, std::uint8_t* band,
                                       float* edge_scratch) {
  const float ratio = static_cast<float>(noise.edge_jump_ratio);
  const int n = noise.edge_band_px;
  auto mark = [&](int u, int row) {
    if (u >= 0 && u < w && row >= 0 && row < h) band[static_cast<std::size_t>(row) * w + u] = 1;
  };
  const float* row = depth + static_cast<std::size_t>(v) * w;
  const float* below = row + w;
  // Pixel u's edges: to the right (right_edge), to the row below (below_edge).
  auto mark_pixel = [&](int u, bool right_edge, bool below_edge) {
    if (right_edge) {
      const bool right_far = row[u + 1] > row[u];
      for (int k = 0; k < n; ++k) mark(right_far ? u + 1 + k : u - k, v);
    }
    if (below_edge) {
      const bool below_far = below[u] > row[u];
      for (int k = 0; k < n; ++k) mark(u, below_far ? v + 1 + k : v - k);
    }
  };
  const bool has_below = v + 1 < h;
  int u = 0;
#if DODGE_NOISE_AVX2
  // Eight pixels a step, as masks (edge_mask(); no flag array). Edges are rare: most steps
  // test the masks and move on.
  (void)edge_scratch;
  if (has_below) {
    const __m256 ratio8 = _mm256_set1_ps(ratio);
    // Sixteen pixels a test, then eight.
    for (; u + 17 <= w; u += 16) {  // row[u + 16] is the last right neighbour read
      const __m256 a0 = _mm256_loadu_ps(row + u), a1 = _mm256_loadu_ps(row + u + 8);
      const int right = edge_mask(a0, _mm256_loadu_ps(row + u + 1), ratio8) |
                        (edge_mask(a1, _mm256_loadu_ps(row + u + 9), ratio8) << 8);
      const int down = edge_mask(a0, _mm256_loadu_ps(below + u), ratio8) |
                       (edge_mask(a1, _mm256_loadu_ps(below + u + 8), ratio8) << 8);
      if ((right | down) == 0) continue;
      for (int l = 0; l < 16; ++l) mark_pixel(u + l, (right >> l) & 1, (down >> l) & 1);
    }
    for (; u + 9 <= w; u += 8) {  // row[u + 8] is the last right neighbour read
      const __m256 a = _mm256_loadu_ps(row + u);
      const int right = edge_mask(a, _mm256_loadu_ps(row + u + 1), ratio8);
      const int down = edge_mask(a, _mm256_loadu_ps(below + u), ratio8);
      if ((right | down) == 0) continue;
      for (int l = 0; l < 8; ++l) mark_pixel(u + l, (right >> l) & 1, (down >> l) & 1);
    }
  }
  // The rest of the row (and the last row: right edges only), pixel by pixel.
  for (; u < w; ++u)
    mark_pixel(u, u + 1 < w && edge_flag(row[u], row[u + 1], ratio) != 0.0f,
               has_below && edge_flag(row[u], below[u], ratio) != 0.0f);
#else
  // flags[u]: 1 for an edge between u and u + 1, 2 for one between rows v and v + 1.
  float* __restrict flags = edge_scratch;
  // Branch-free flag loops (they vectorise); edges are rare, so the marking mostly skips.
  if (has_below) {
    for (int k = 0; k + 1 < w; ++k)
      flags[k] = edge_flag(row[k], row[k + 1], ratio) + 2.0f * edge_flag(row[k], below[k], ratio);
    flags[w - 1] = 2.0f * edge_flag(row[w - 1], below[w - 1], ratio);
  } else {
    for (int k = 0; k + 1 < w; ++k) flags[k] = edge_flag(row[k], row[k + 1], ratio);
    flags[w - 1] = 0.0f;
  }
  for (; u < w; ++u) {
    // Eight flags at a time: +0.0f is all zero bits.
    if ((u & 7) == 0 && u + 8 <= w) {
      std::uint64_t bits[4];
      std::memcpy(bits, flags + u, sizeof bits);
      if ((bits[0] | bits[1] | bits[2] | bits[3]) == 0) {
        u += 7;
        continue;
      }
    }
    if (flags[u] == 0.0f) continue;
    mark_pixel(u, flags[u] != 2.0f, flags[u] >= 2.0f);  // 1 or 3: right; 2 or 3: below
  }
#endif
}

// The noisy millimetres of n pixels in [z_min, z_max] (0 for the others; to_mm() without its
// tests, as no noise value leaves (0.5 mm, 65.535 m]) and their hit flags, x_q the pixels'
// Gaussians (NormalSequence's multiples of 2^-12). Branch-free: the loop vectorises. In float
// (rn's _f fields): a depth below 65.536 m times 1000 has at least 2^-8 mm of resolution.
DODGE_NOISE_TARGET void noisy_run(const float* __restrict z, const std::int16_t* __restrict x_q,
                                  int n, const RowNoise& rn, std::int32_t* __restrict mm,
                                  std::int32_t* __restrict hit_flag) {
  const float z_min = rn.z_min_f, z_max = rn.z_max_f, s = rn.sigma_per_z2_f;
  const float scale = static_cast<float>(NormalSequence::kScale);
  for (int k = 0; k < n; ++k) {
    const float zk = z[k];
    const float keep = (zk >= z_min ? 1.0f : 0.0f) * (zk <= z_max ? 1.0f : 0.0f);
    // Kept: z itself (x 1); otherwise 0, also for +inf (clamped to z_max first, x 0).
    const float zc = (zk <= z_max ? zk : z_max) * keep;
    const float x = static_cast<float>(x_q[k]) * scale;
    // At least 1 when kept, 0 when not.
    mm[k] = static_cast<std::int32_t>((zc + s * (zc * zc) * x) * 1000.0f + keep * 0.5f);
    hit_flag[k] = zk < kNoHitDepth ? 1 : 0;
  }
}

#if DODGE_NOISE_AVX2
// noisy_run() and the millimetres' store and counts in one pass, eight pixels a vector: the same
// operations in the same order lane by lane (keep as a mask: z x 1 = z, and 0 x z = +0 = the
// masked value; the truncating conversion; packus, as every value is in [0, 65535] here), so
// the same image; kept and hit count the pixels with mm != 0 and with a hit.
DODGE_NOISE_TARGET void noisy_run_avx2(const float* z, const std::int16_t* x_q, int n,
                                       const RowNoise& rn, std::uint16_t* out, int& kept,
                                       int& hit) {
  const __m256 z_min = _mm256_set1_ps(rn.z_min_f), z_max = _mm256_set1_ps(rn.z_max_f);
  const __m256 s = _mm256_set1_ps(rn.sigma_per_z2_f);
  const __m256 scale = _mm256_set1_ps(static_cast<float>(NormalSequence::kScale));
  const __m256 thousand = _mm256_set1_ps(1000.0f), half = _mm256_set1_ps(0.5f);
  const __m256 no_hit = _mm256_set1_ps(std::numeric_limits<float>::infinity());
  __m256i zeros = _mm256_setzero_si256();
  __m256i hits = _mm256_setzero_si256();
  int k = 0;
  for (; k + 8 <= n; k += 8) {
    const __m256 zk = _mm256_loadu_ps(z + k);
    const __m256 keep = _mm256_and_ps(_mm256_cmp_ps(zk, z_min, _CMP_GE_OQ),
                                      _mm256_cmp_ps(zk, z_max, _CMP_LE_OQ));
    const __m256 zc = _mm256_and_ps(zk, keep);
    const __m256i q = _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(x_q + k)));
    const __m256 x = _mm256_mul_ps(_mm256_cvtepi32_ps(q), scale);
    const __m256 noise = _mm256_mul_ps(_mm256_mul_ps(s, _mm256_mul_ps(zc, zc)), x);
    const __m256 y = _mm256_add_ps(_mm256_mul_ps(_mm256_add_ps(zc, noise), thousand),
                                   _mm256_and_ps(keep, half));
    const __m256i mm = _mm256_cvttps_epi32(y);
    const __m128i packed = _mm_packus_epi32(_mm256_castsi256_si128(mm), _mm256_extracti128_si256(mm, 1));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + k), packed);
    // Lane counters (a true comparison is -1): no scalar work per vector.
    zeros = _mm256_sub_epi32(zeros, _mm256_cmpeq_epi32(mm, _mm256_setzero_si256()));
    hits = _mm256_sub_epi32(hits, _mm256_castps_si256(_mm256_cmp_ps(zk, no_hit, _CMP_LT_OQ)));
  }
  alignas(32) std::int32_t hit_lanes[8];
  alignas(32) std::int32_t zero_lanes[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(hit_lanes), hits);
  _mm256_store_si256(reinterpret_cast<__m256i*>(zero_lanes), zeros);
  int zero_count = 0;
  for (int l = 0; l < 8; ++l) {
    zero_count += zero_lanes[l];
    hit += hit_lanes[l];
  }
  kept += k - zero_count;
  // The last pixels: noisy_run()'s expression.
  const float zmin = rn.z_min_f, zmax = rn.z_max_f, sz = rn.sigma_per_z2_f;
  const float scale1 = static_cast<float>(NormalSequence::kScale);
  for (; k < n; ++k) {
    const float zk = z[k];
    const float keep = (zk >= zmin ? 1.0f : 0.0f) * (zk <= zmax ? 1.0f : 0.0f);
    const float zc = (zk <= zmax ? zk : zmax) * keep;
    const float x = static_cast<float>(x_q[k]) * scale1;
    const auto mm = static_cast<std::int32_t>((zc + sz * (zc * zc) * x) * 1000.0f + keep * 0.5f);
    out[k] = static_cast<std::uint16_t>(mm);
    kept += mm != 0 ? 1 : 0;
    hit += zk < std::numeric_limits<float>::infinity() ? 1 : 0;
  }
}
#endif

// The same with to_mm()'s tests (noise that may leave the mm range), in double.
DODGE_NOISE_TARGET void checked_run(const float* z, const std::int16_t* x_q, int n,
                                    const RowNoise& rn, std::int32_t* mm, std::int32_t* hit_flag) {
  const double z_min = rn.z_min_f, z_max = rn.z_max_f, s = rn.sigma_per_z2;
  for (int k = 0; k < n; ++k) {
    const double zk = z[k];
    const bool keep = zk >= z_min && zk <= z_max;
    const double x = static_cast<double>(x_q[k]) * NormalSequence::kScale;
    // -1: kept, but the noisy depth reads 0 (negative or beyond 65.535 m), not a dropout.
    const std::uint16_t m = keep ? to_mm(zk + s * (zk * zk) * x) : std::uint16_t{0};
    mm[k] = keep ? (m != 0 ? std::int32_t{m} : -1) : 0;
    hit_flag[k] = zk < kNoHitDepth ? 1 : 0;
  }
}

// Pixels [i0, i0 + w) with the noise model; returns the dropped ones, counts hits. In passes
// over the row: the noisy depths of the pixels in [z_min, z_max] with their Gaussians read
// from NormalSequence (noisy_run(), or checked_run()); then the sparse dropouts: the band's edge
// dropouts (band bytes set to 2 when dropped: the row's band is final) and the random ones
// from the gaps.
DODGE_NOISE_TARGET int measure_row(const float* exact_m, std::uint8_t* band, int i0, int w,
                                   const RowNoise& rn, DropoutGaps& gaps,
                                   const RowScratch& scratch, std::uint16_t* depth_mm, int& hits) {
  const float* z = exact_m + i0;
  std::uint8_t* b = band + i0;
  std::uint16_t* __restrict out = depth_mm + i0;
  std::int32_t* __restrict hit_flag = scratch.hit;
  std::int32_t* __restrict mm = scratch.mm;
  const float z_min = rn.z_min_f, z_max = rn.z_max_f;
  // The Gaussians of pixels [i0, i0 + w): the sequence from (offset + i0) mod its length, in
  // at most two runs (it wraps).
  const std::uint32_t start = (rn.offset + static_cast<std::uint32_t>(i0)) & NormalSequence::kMask;
  const int first = static_cast<int>(std::min<std::int64_t>(w, NormalSequence::kLength - start));
  int hit = 0, kept = 0;
#if DODGE_NOISE_AVX2
  if (rn.in_encodable_range) {
    noisy_run_avx2(z, rn.sequence + start, first, rn, out, kept, hit);
    noisy_run_avx2(z + first, rn.sequence, w - first, rn, out + first, kept, hit);
  } else
#endif
  {
    auto run = rn.in_encodable_range ? noisy_run : checked_run;
    run(z, rn.sequence + start, first, rn, mm, hit_flag);
    run(z + first, rn.sequence, w - first, rn, mm + first, hit_flag + first);
    // mm: the millimetres of kept pixels (>= 1), 0 for those out of range, -1 for kept ones
    // whose noisy depth left the mm range (they read 0 but are not dropouts: checked_run).
    for (int k = 0; k < w; ++k) {
      const std::int32_t m = mm[k];
      out[k] = static_cast<std::uint16_t>(m > 0 ? m : 0);
      kept += m != 0 ? 1 : 0;
      hit += hit_flag[k];
    }
  }
  int dropped = hit - kept;  // the hits out of range
  auto kept_pixel = [&](int k) { return z[k] >= z_min && z[k] <= z_max; };
  // Edge dropouts: band pixels, 32 then eight bytes at a time (zero but beside edges).
  for (int k = 0; k < w; ++k) {
    if ((k & 31) == 0 && k + 32 <= w) {
      std::uint64_t words[4];
      std::memcpy(words, b + k, sizeof words);
      if ((words[0] | words[1] | words[2] | words[3]) == 0) {
        k += 31;
        continue;
      }
    }
    if ((k & 7) == 0 && k + 8 <= w) {
      std::uint64_t word;
      std::memcpy(&word, b + k, sizeof word);
      if (word == 0) {
        k += 7;
        continue;
      }
    }
    if (b[k] == 0 || !kept_pixel(k)) continue;
    const auto draw = static_cast<std::uint32_t>(pixel_random(rn.key ^ kEdgeStream, i0 + k) >> 48);
    if (draw < rn.edge_threshold) {
      out[k] = 0;
      b[k] = 2;
      ++dropped;
    }
  }
  // Random dropouts of this row.
  for (std::int64_t i = gaps.next(); i < i0 + w; gaps.advance(), i = gaps.next()) {
    const int k = static_cast<int>(i - i0);
    if (kept_pixel(k) && b[k] != 2) {
      out[k] = 0;
      ++dropped;
    }
  }
  hits += hit;
  return dropped;
}

// The rows of a noisy frame, while they are in cache: step s marks the edges of row s (rows
// s - n + 1 .. s + n), after which row s - n + 1 has its final band and is measured. A band row
// is cleared when it first becomes reachable (step r - n). Steps [s_begin, s_end) (step s
// reads exact rows s and s + 1; all steps: 0 .. h + max(n - 1, 0)); returns the dropped pixels.
DODGE_NOISE_TARGET int noisy_steps(const float* exact_m, int w, int h, const DepthNoise& noise,
                                   const RowNoise& rn, DropoutGaps& gaps, std::uint8_t* band,
                                   float* edge_flags, const RowScratch& scratch,
                                   std::uint16_t* depth_mm, int& hits, int s_begin, int s_end) {
  const int n = noise.edge_band_px;
  const std::size_t ws = static_cast<std::size_t>(w);
  auto clear_band_row = [&](int r) {
    if (r >= 0 && r < h) std::fill(band + r * ws, band + (r + 1) * ws, std::uint8_t{0});
  };
  if (s_begin == 0) {
    if (n == 0) std::fill(band, band + ws * static_cast<std::size_t>(h), std::uint8_t{0});
    for (int r = 0; r < n; ++r) clear_band_row(r);
  }
  int dropped = 0;
  const int lag = n > 0 ? n - 1 : 0;  // row s - lag is final after step s
  for (int s = s_begin; s < s_end; ++s) {
    if (s < h && n > 0) {
      clear_band_row(s + n);
      mark_row_edges(exact_m, w, h, s, noise, band, edge_flags);
    }
    const int r = s - lag;
    if (r >= 0)
      dropped += measure_row(exact_m, band, static_cast<int>(r * ws), w, rn, gaps, scratch,
                             depth_mm, hits);
  }
  return dropped;
}

// The noise-free image: to_mm(z) of the float depth as double, in a branch-free form (z in
// (0, 65.535] gives a valid mm); returns the hits.
DODGE_NOISE_TARGET int exact_frame(const float* exact_m, int pixels, std::uint16_t* depth_mm) {
  int hit = 0;
  for (int i = 0; i < pixels; ++i) {
    const double z = exact_m[i];
    const bool valid = z > 0.0 && z <= 65.535;
    const auto mm = static_cast<std::int32_t>((valid ? z : 0.0) * 1000.0 + 0.5);
    depth_mm[i] = valid ? static_cast<std::uint16_t>(mm < 1 ? 1 : mm) : std::uint16_t{0};
    hit += z < kNoHitDepth ? 1 : 0;
  }
  return hit;
}
