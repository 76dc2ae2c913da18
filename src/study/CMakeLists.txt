# src/study in four wings, included one way: the runner (study_runner, study_types.cc)
# -> types/ -> run/ -> reports/ -> config/.
target_sources(posebudget_core PRIVATE
  study_runner.cc
  study_types.cc
  config/cell_generation.cc
  config/hole_list.cc
  config/layout_optimisation_settings.cc
  config/piece_configs.cc
  config/plausibility.cc
  config/precision_settings.cc
  config/robot_config.cc
  config/study.cc
  reports/capability_report.cc
  reports/histogram_report.cc
  reports/reports.cc
  run/layout_runs.cc
  run/memory_estimate.cc
  run/precision.cc
  run/study_analysis.cc
  run/variant_runs.cc
  types/allocation.cc
  types/budget.cc
  types/layout_optimisation.cc
  types/layouts.cc
  types/monte_carlo.cc
  types/scenarios.cc
  types/sweep.cc)
