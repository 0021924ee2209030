// One Ipopt run (interior point, limited-memory quasi-Newton Hessian, gradients
// by the problem or by parallel central differences). Internal to optim/.
#pragma once

#include <vector>

#include <railopt/optim/batch_evaluator.h>
#include <railopt/optim/optimizer.h>

namespace railopt::optim {

StartSummary RunIpopt(const Problem& instance, const std::vector<double>& lower,
                      const std::vector<double>& upper, const std::vector<double>& z0, int budget,
                      const OptimizerOptions& options, int start_index,
                      const BatchEvaluator* batch);

}  // namespace railopt::optim
