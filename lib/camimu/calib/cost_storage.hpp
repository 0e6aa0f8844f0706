// Owner of the cost and loss functions of a ceres::Problem.
//
// Problems here are built with CostStorage::problem_options(), which leaves the cost and loss
// functions unowned: with ownership, Ceres keeps one std::map entry per cost function and per
// loss object (measured: ~2 s on a 1-hour recording when every interval was its own block).
// Losses are shared (Ceres and the normal-equation sums only call their const Evaluate).
// Declare the storage before the problem so that it outlives it.
#pragma once
#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <memory>
#include <utility>
#include <vector>

namespace camimu {

class CostStorage {
 public:
  static ceres::Problem::Options problem_options(ceres::EvaluationCallback* callback = nullptr) {
    ceres::Problem::Options o;
    o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.evaluation_callback = callback;
    return o;
  }

  template <class Cost, class... Args>
  Cost* make(Args&&... args) {
    auto cost = std::make_unique<Cost>(std::forward<Args>(args)...);
    Cost* raw = cost.get();
    costs_.push_back(std::move(cost));
    return raw;
  }

  // Takes ownership of `loss` (may be null, returned unchanged).
  ceres::LossFunction* keep(ceres::LossFunction* loss) {
    if (loss) losses_.emplace_back(loss);
    return loss;
  }

  // Takes ownership of `manifold`.
  ceres::Manifold* keep_manifold(ceres::Manifold* manifold) {
    manifolds_.emplace_back(manifold);
    return manifold;
  }

 private:
  std::vector<std::unique_ptr<ceres::CostFunction>> costs_;
  std::vector<std::unique_ptr<ceres::LossFunction>> losses_;
  std::vector<std::unique_ptr<ceres::Manifold>> manifolds_;
};

}  // namespace camimu
