target_sources(posebudget_core PRIVATE cell_plan.cc)
