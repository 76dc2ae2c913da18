#include "study/study_runner.h"

#include "study/reports/reports.h"
#include "study/run/variant_runs.h"

namespace posebudget {

StudyOutcome RunStudy(const Study& study, const StudyRunOptions& options) {
  // Before any sample: a report folder that cannot be written (or is not
  // ours to replace) is found now, not after the run.
  CheckReportFolder(study, options.output_directory);
  try {
    return StudyTypeOf(study.type).run(study, options);
  } catch (const StudyInterrupted& stop) {
    StudyOutcome outcome;
    outcome.interrupted = true;
    outcome.samples_done = stop.samples_done;
    outcome.samples_total = stop.samples_total;
    return outcome;
  }
}

}  // namespace posebudget
