#include "sim/simd_kernel.hpp"

namespace dodge::sim {

bool simd_kernel_available(SimdKernel kernel) {
  switch (kernel) {
    case SimdKernel::Auto:
    case SimdKernel::Portable:
      return true;
    case SimdKernel::Avx2:
#if defined(__x86_64__) && defined(__GNUC__)
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
  }
  return false;
}

bool use_avx2(SimdKernel kernel) {
  static const bool have = simd_kernel_available(SimdKernel::Avx2);  // looked up once
  return kernel != SimdKernel::Portable && have;
}

}  // namespace dodge::sim
