#pragma once
// Which code the renderer's pixel loops run: Portable C++ (SSE2 on x86-64, NEON on aarch64), or
// on an x86-64 CPU with AVX2 the same source built for AVX2 (depth_noise_rows.inc,
// plane_raster_rows.inc). Every kernel renders the same image, bit for bit (tests/sim): integer
// hashing, table lookups and IEEE float / double operations without contraction (-ffp-contract=off) or
// reassociation. Auto takes AVX2 where the CPU has it; a kernel the CPU lacks runs as Portable.
namespace dodge::sim {

enum class SimdKernel { Auto, Portable, Avx2 };

// Whether `kernel` runs as itself on this CPU (Auto and Portable always do).
bool simd_kernel_available(SimdKernel kernel);

// True when `kernel` means the AVX2 code here (Avx2 or Auto, and the CPU has AVX2).
bool use_avx2(SimdKernel kernel);

}  // namespace dodge::sim
