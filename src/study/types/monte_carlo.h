// type: monte_carlo — one Monte Carlo run of the study's cell: the panel's
// residual errors after calibration and compensation, per hole and panel,
// fixed at study.samples or block by block to a precision (study.precision).
#pragma once

#include <cstdint>

#include "study/config/study.h"
#include "study/run/run_options.h"

namespace posebudget {

std::int64_t MonteCarloSamples(const Study& study);
StudyOutcome RunMonteCarloStudy(const Study& study, const StudyRunOptions& options);

}  // namespace posebudget
