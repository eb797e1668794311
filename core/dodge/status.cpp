#include "dodge/status.hpp"

namespace dodge {

const char* to_string(Status status) {
  switch (status) {
    case Status::Ok: return "ok";
    case Status::InvalidInput: return "invalid_input";
    case Status::CapacityExceeded: return "capacity_exceeded";
    case Status::MaxIterations: return "max_iterations";
    case Status::Infeasible: return "infeasible";
    case Status::NumericalFailure: return "numerical_failure";
    case Status::NotReady: return "not_ready";
  }
  return "unknown";
}

}  // namespace dodge
