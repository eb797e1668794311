#include "dodge/qp/qp_types.hpp"

namespace dodge::qp {

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::Solved: return "solved";
    case QpStatus::MaxIterations: return "max_iterations";
    case QpStatus::PrimalInfeasible: return "primal_infeasible";
    case QpStatus::InvalidInput: return "invalid_input";
    case QpStatus::NumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

}  // namespace dodge::qp
