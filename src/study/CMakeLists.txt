target_sources(posebudget_core PRIVATE robot_config.cc piece_configs.cc study.cc reports.cc
  study_runner.cc study_analysis.cc variant_runs.cc budget_study.cc layout_study.cc sweep_study.cc precision.cc
  capability_report.cc histogram_report.cc layout_runs.cc layout_optimisation_settings.cc
  layout_optimisation_study.cc scenario_study.cc cost_allocation_study.cc
  memory_estimate.cc)
