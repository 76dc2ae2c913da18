target_sources(posebudget_core PRIVATE workpiece_surface.cc layout_objective.cc layout_search.cc)
