// Runs a study of any type and writes its reports: the one entry point the
// CLI calls.
#pragma once

#include <cstdint>

#include "study/config/study.h"
#include "study/run/run_options.h"

namespace posebudget {

StudyOutcome RunStudy(const Study& study, const StudyRunOptions& options);

}  // namespace posebudget
