#pragma once
// The status every core call returns. Core never throws: a call reports what happened here and
// puts counts and residuals in its own info struct.

namespace dodge {

enum class Status : unsigned char {
  Ok = 0,
  InvalidInput,      // an input failed validation; the callee changed nothing
  CapacityExceeded,  // more items than a compile-time capacity; the most relevant were kept
  MaxIterations,     // an iterative solver stopped at its cap; the best iterate is returned
  Infeasible,        // the constraints admit no solution
  NumericalFailure,  // a factorisation or solve broke down (e.g. loss of definiteness)
  NotReady,          // called before the data it needs has arrived (e.g. no pose yet)
};

// A short, stable, human-readable name ("ok", "invalid_input", ...), used in logs and CSV.
const char* to_string(Status status);

inline bool ok(Status status) { return status == Status::Ok; }

}  // namespace dodge
