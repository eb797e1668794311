#pragma once
// Inverse error function, used by the chance constraints (eq. 12: erfinv(1 - 2 delta)).

namespace dodge {

// erfinv(y) for y in (-1, 1), accurate to 1e-12 relative (in practice a few ulp); +-inf at
// +-1 and NaN outside [-1, 1] or for NaN input.
double erfinv(double y);

}  // namespace dodge
