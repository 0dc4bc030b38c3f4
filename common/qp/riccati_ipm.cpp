// Non-template parts of the Riccati interior-point solver and its instantiations for the
// kite (NX = 2: theta, phi deviation; NU = 1: heading deviation) and a 3-state/2-input
// check size.
#include "qp/riccati_ipm.hpp"

namespace kite::qp {

const char* to_string(QpStatus s) {
  switch (s) {
    case QpStatus::kSolved:
      return "solved";
    case QpStatus::kMaxIterations:
      return "max_iterations";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kNumericalError:
      return "numerical_error";
    case QpStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

template class RiccatiIpm<2, 1>;
template class RiccatiIpm<3, 2>;

}  // namespace kite::qp
