// The noise's row kernels, included by depth_noise.cpp once per instruction set it dispatches
// to: inside a namespace of their own, with DODGE_NOISE_TARGET on every function (empty for the
// portable build; target("avx2") on x86-64) and DODGE_NOISE_AVX2 set for the AVX2 copy. Integer
// hashing, table lookups and IEEE double arithmetic without contraction (-ffp-contract=off)
// or reassociation: every copy computes the same image, bit for bit (tests/sim).

// Step v of the edge marking: the edges right of row v's pixels and those between rows v and
// v + 1 mark the band on their far side (rows v - n + 1 .. v + n).
DODGE_NOISE_TARGET void mark_row_edges(const double* depth, int w, int h, int v,
                                       const DepthNoise& noise, std::uint8_t* band,
                                       double* edge_scratch) {
  const double ratio = noise.edge_jump_ratio;
  const int n = noise.edge_band_px;
  auto mark = [&](int u, int row) {
    if (u >= 0 && u < w && row >= 0 && row < h) band[static_cast<std::size_t>(row) * w + u] = 1;
  };
  // flags[u]: 1 for an edge between u and u + 1, 2 for one between rows v and v + 1.
  double* __restrict flags = edge_scratch;
  const double* row = depth + static_cast<std::size_t>(v) * w;
  const double* below = row + w;
  // Branch-free flag loops (they vectorise); edges are rare, so the marking mostly skips.
  if (v + 1 < h) {
    for (int u = 0; u + 1 < w; ++u)
      flags[u] = edge_flag(row[u], row[u + 1], ratio) + 2.0 * edge_flag(row[u], below[u], ratio);
    flags[w - 1] = 2.0 * edge_flag(row[w - 1], below[w - 1], ratio);
  } else {
    for (int u = 0; u + 1 < w; ++u) flags[u] = edge_flag(row[u], row[u + 1], ratio);
    flags[w - 1] = 0.0;
  }
  for (int u = 0; u < w; ++u) {
#if DODGE_NOISE_AVX2
    // Eight flags at a time: +0.0 is all zero bits.
    if ((u & 7) == 0 && u + 8 <= w) {
      const __m256i any = _mm256_or_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(flags + u)),
                                          _mm256_loadu_si256(reinterpret_cast<const __m256i*>(flags + u + 4)));
      if (_mm256_testz_si256(any, any)) {
        u += 7;
        continue;
      }
    }
#endif
    // Four flags at a time: +0.0 is all zero bits.
    if ((u & 3) == 0 && u + 4 <= w) {
      std::uint64_t bits[4];
      std::memcpy(bits, flags + u, sizeof bits);
      if ((bits[0] | bits[1] | bits[2] | bits[3]) == 0) {
        u += 3;
        continue;
      }
    }
    if (flags[u] == 0.0) continue;
    if (flags[u] != 2.0) {  // 1 or 3: an edge to the right
      const bool right_far = row[u + 1] > row[u];
      for (int k = 0; k < n; ++k) mark(right_far ? u + 1 + k : u - k, v);
    }
    if (flags[u] >= 2.0) {
      const bool below_far = below[u] > row[u];
      for (int k = 0; k < n; ++k) mark(u, below_far ? v + 1 + k : v - k);
    }
  }
}

#if DODGE_NOISE_AVX2
// a * c mod 2^64 per lane, c = c_hi 2^32 + c_lo: a_lo c_lo + ((a_hi c_lo + a_lo c_hi) << 32).
DODGE_NOISE_TARGET inline __m256i mul64(__m256i a, __m256i c_lo, __m256i c_hi) {
  const __m256i lo = _mm256_mul_epu32(a, c_lo);
  const __m256i cross =
      _mm256_add_epi64(_mm256_mul_epu32(_mm256_srli_epi64(a, 32), c_lo), _mm256_mul_epu32(a, c_hi));
  return _mm256_add_epi64(lo, _mm256_slli_epi64(cross, 32));
}
#endif

// The Gaussians of pixels [i0, i0 + w): pixels 2j and 2j + 1 take the high and the middle 24
// bits of pixel_random(key, j). The AVX2 copy hashes four values a vector (64-bit products from
// 32-bit ones: AVX2 has no 64-bit multiply) into `bits` and looks them up after; the portable
// one hashes and looks up a pair at a time.
DODGE_NOISE_TARGET void row_gaussians(int i0, int w, const RowNoise& rn, std::uint32_t* bits,
                                      double* __restrict normals) {
  const NormalTable& table = *rn.normal;
#if DODGE_NOISE_AVX2
  // bits[m] for the pixel with index 2 j0 + m, j0 = i0 / 2: the values j0 .. j1 - 1.
  const std::uint64_t j0 = static_cast<std::uint64_t>(i0) >> 1;
  const int pairs = static_cast<int>(((static_cast<std::uint64_t>(i0) + w + 1) >> 1) - j0);
  const __m256i step = _mm256_set1_epi64x(static_cast<long long>(4 * kGoldenGamma));
  const __m256i mask24 = _mm256_set1_epi64x(0xFFFFFF);
  const __m256i m1_lo = _mm256_set1_epi64x(0xBF58476D1CE4E5B9ull & 0xFFFFFFFFull);
  const __m256i m1_hi = _mm256_set1_epi64x(0xBF58476D1CE4E5B9ull >> 32);
  const __m256i m2_lo = _mm256_set1_epi64x(0x94D049BB133111EBull & 0xFFFFFFFFull);
  const __m256i m2_hi = _mm256_set1_epi64x(0x94D049BB133111EBull >> 32);
  // Counters key + (j + 1) golden for j = j0 .. j0 + 3 (wrapping, as the scalar form).
  const std::uint64_t c0 = rn.key + (j0 + 1) * kGoldenGamma;
  __m256i counter = _mm256_set_epi64x(static_cast<long long>(c0 + 3 * kGoldenGamma),
                                      static_cast<long long>(c0 + 2 * kGoldenGamma),
                                      static_cast<long long>(c0 + kGoldenGamma),
                                      static_cast<long long>(c0));
  int j = 0;
  for (; j + 4 <= pairs; j += 4) {
    __m256i z = counter;
    z = mul64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 30)), m1_lo, m1_hi);
    z = mul64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 27)), m2_lo, m2_hi);
    z = _mm256_xor_si256(z, _mm256_srli_epi64(z, 31));
    // Little-endian 64-bit lanes (middle << 32) | high: bits 2j = high, 2j + 1 = middle.
    const __m256i high = _mm256_srli_epi64(z, 40);
    const __m256i middle = _mm256_and_si256(_mm256_srli_epi64(z, 16), mask24);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(bits + 2 * j),
                        _mm256_or_si256(high, _mm256_slli_epi64(middle, 32)));
    counter = _mm256_add_epi64(counter, step);
  }
  for (; j < pairs; ++j) {
    const std::uint64_t r = pixel_random(rn.key, j0 + static_cast<std::uint64_t>(j));
    bits[2 * j] = static_cast<std::uint32_t>(r >> 40);
    bits[2 * j + 1] = static_cast<std::uint32_t>((r >> 16) & 0xFFFFFFu);
  }
  // Lookups four at a time: gathered chords, the rare tail values (1 in 256) after, scalar.
  const std::uint32_t* b = bits + (i0 & 1);
  const __m128i exact_cells = _mm_set1_epi32(static_cast<int>(NormalTable::kExactCells));
  // cell - kExactCells >= 4096 - 2 kExactCells unsigned, as a signed test after flipping the sign bit.
  const __m128i chord_limit = _mm_set1_epi32(static_cast<int>(
      (4096u - 2u * NormalTable::kExactCells - 1u) ^ 0x80000000u));
  const __m128i sign = _mm_set1_epi32(static_cast<int>(0x80000000u));
  const __m128i fraction_mask = _mm_set1_epi32(static_cast<int>(NormalTable::kFractionMask));
  const __m256d zero = _mm256_setzero_pd();
  const __m256d all_lanes = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  const double* bases = table.bases();
  const double* steps = table.steps();
  int u = 0;
  for (; u + 4 <= w; u += 4) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + u));
    const __m128i cell = _mm_srli_epi32(v, NormalTable::kFractionBits);
    const __m128i off = _mm_xor_si128(_mm_sub_epi32(cell, exact_cells), sign);
    const int tails = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(off, chord_limit)));
    // Tail lanes gather cell 0's (unused) chord, so every index stays in the table.
    const __m128i safe_cell = _mm_andnot_si128(_mm_cmpgt_epi32(off, chord_limit), cell);
    const __m256d frac = _mm256_cvtepi32_pd(_mm_and_si128(v, fraction_mask));
    // The masked form with a zero source: the plain one trips GCC 12's -Wmaybe-uninitialized.
    const __m256d base = _mm256_mask_i32gather_pd(zero, bases, safe_cell, all_lanes, 8);
    const __m256d stepv = _mm256_mask_i32gather_pd(zero, steps, safe_cell, all_lanes, 8);
    _mm256_storeu_pd(normals + u, _mm256_add_pd(base, _mm256_mul_pd(stepv, frac)));
    if (tails != 0)
      for (int l = 0; l < 4; ++l)
        if (tails & (1 << l)) normals[u + l] = table.normal(b[u + l]);
  }
  for (; u < w; ++u) normals[u] = table.normal(b[u]);
#else
  (void)bits;
  auto middle = [](std::uint64_t r) { return static_cast<std::uint32_t>((r >> 16) & 0xFFFFFFu); };
  auto high = [](std::uint64_t r) { return static_cast<std::uint32_t>(r >> 40); };
  int u = 0;
  if (i0 & 1) {
    normals[0] = table.normal(middle(pixel_random(rn.key, static_cast<std::uint64_t>(i0) >> 1)));
    u = 1;
  }
  for (; u + 1 < w; u += 2) {
    const std::uint64_t r = pixel_random(rn.key, static_cast<std::uint64_t>(i0 + u) >> 1);
    normals[u] = table.normal(high(r));
    normals[u + 1] = table.normal(middle(r));
  }
  if (u < w) normals[u] = table.normal(high(pixel_random(rn.key, static_cast<std::uint64_t>(i0 + u) >> 1)));
#endif
}

// Pixels [i0, i0 + w) with the noise model; returns the dropped ones, counts hits. In passes
// over the row: the Gaussians (row_gaussians()); the noisy depths of the pixels in
// [z_min, z_max] (branch-free: the loop vectorises); then the sparse dropouts: the band's edge
// dropouts (band bytes set to 2 when dropped: the row's band is final) and the random ones
// from the gaps.
DODGE_NOISE_TARGET int measure_row(const double* exact_m, std::uint8_t* band, int i0, int w,
                                   const RowNoise& rn, DropoutGaps& gaps,
                                   const RowScratch& scratch, std::uint16_t* depth_mm, int& hits) {
  const double* z = exact_m + i0;
  std::uint8_t* b = band + i0;
  std::uint16_t* __restrict out = depth_mm + i0;
  double* __restrict normals = scratch.normals;
  std::int32_t* __restrict hit_flag = scratch.hit;
  std::int32_t* __restrict mm = scratch.mm;
  row_gaussians(i0, w, rn, scratch.bits, normals);

  const double z_min = rn.z_min, z_max = rn.z_max, s = rn.sigma_per_z2;
  int hit = 0, kept = 0;
  if (rn.in_encodable_range) {
    for (int k = 0; k < w; ++k) {
      const double zk = z[k];
      const double keep = (zk >= z_min ? 1.0 : 0.0) * (zk <= z_max ? 1.0 : 0.0);
      // Kept: z itself (x 1); otherwise 0, also for +inf (clamped to z_max first, x 0).
      const double zc = (zk <= z_max ? zk : z_max) * keep;
      // to_mm(z + sigma_z N) without its tests (no noise value leaves (0.5 mm, 65.535 m]):
      // at least 1 when kept, 0 when not.
      mm[k] = static_cast<std::int32_t>((zc + s * (zc * zc) * normals[k]) * 1000.0 + keep * 0.5);
      hit_flag[k] = zk < kNoHitDepth ? 1 : 0;
    }
    for (int k = 0; k < w; ++k) {
      out[k] = static_cast<std::uint16_t>(mm[k]);
      kept += mm[k] != 0 ? 1 : 0;
      hit += hit_flag[k];
    }
  } else {
    for (int k = 0; k < w; ++k) {
      const bool keep = z[k] >= z_min && z[k] <= z_max;
      out[k] = keep ? to_mm(z[k] + s * (z[k] * z[k]) * normals[k]) : std::uint16_t{0};
      kept += keep ? 1 : 0;
      hit += z[k] < kNoHitDepth ? 1 : 0;
    }
  }
  int dropped = hit - kept;  // the hits out of range
  auto kept_pixel = [&](int k) { return z[k] >= z_min && z[k] <= z_max; };
  // Edge dropouts: band pixels, eight bytes at a time (zero but beside edges).
  for (int k = 0; k < w; ++k) {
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
// is cleared when it first becomes reachable (step r - n).
DODGE_NOISE_TARGET int noisy_frame(const double* exact_m, int w, int h, const DepthNoise& noise,
                                   const RowNoise& rn, DropoutGaps& gaps, std::uint8_t* band,
                                   double* edge_flags, const RowScratch& scratch,
                                   std::uint16_t* depth_mm, int& hits) {
  const int n = noise.edge_band_px;
  const std::size_t ws = static_cast<std::size_t>(w);
  auto clear_band_row = [&](int r) {
    if (r >= 0 && r < h) std::fill(band + r * ws, band + (r + 1) * ws, std::uint8_t{0});
  };
  if (n == 0) std::fill(band, band + ws * static_cast<std::size_t>(h), std::uint8_t{0});
  for (int r = 0; r < n; ++r) clear_band_row(r);
  int dropped = 0;
  const int lag = n > 0 ? n - 1 : 0;  // row s - lag is final after step s
  for (int s = 0; s < h + lag; ++s) {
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

// The noise-free image: to_mm(z) in a branch-free form (z in (0, 65.535] gives a valid mm);
// returns the hits.
DODGE_NOISE_TARGET int exact_frame(const double* exact_m, int pixels, std::uint16_t* depth_mm) {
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
