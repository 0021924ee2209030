// The markdown report a reproduce study writes into --out: the headline count
// of distinct thesis figures, the thesis rows, then identities, derived
// figures, diagnostics and the figures not attempted, each in its own table.
#pragma once

#include <string>

#include <railopt/runner/kinds/reproduce/reproduce_result.h>

namespace railopt::runner {

std::string ReproductionMarkdown(const StudyResult& result, const ReproduceResult& rows,
                                 const std::string& command);

// The metric column of a row: the metric, or its ratio to / reduction from
// the reference case.
std::string ComparedQuantity(const Expectation& row);

}  // namespace railopt::runner
