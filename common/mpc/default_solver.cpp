// The MPC's default QP solver: the structured Riccati interior-point method of common/qp.
#include "mpc/path_following_mpc.hpp"
#include "qp/riccati_ipm.hpp"

namespace kite::mpc {
namespace {

class RiccatiSolver final : public QpSolverInterface {
 public:
  RiccatiSolver(int horizon, const qp::IpmSettings& s) : ipm_(horizon, s) {}
  qp::QpStats solve(const MpcQp& problem, MpcQpSolution* solution) override {
    return ipm_.solve(problem, solution);
  }
  void reset_warm_start() override { ipm_.reset_warm_start(); }

 private:
  qp::RiccatiIpm<2, 1> ipm_;
};

}  // namespace

std::unique_ptr<QpSolverInterface> make_default_solver(int horizon, const qp::IpmSettings& s) {
  return std::make_unique<RiccatiSolver>(horizon, s);
}

}  // namespace kite::mpc
