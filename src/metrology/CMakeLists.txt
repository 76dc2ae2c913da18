target_sources(posebudget_core PRIVATE tracker.cc tracker_fit.cc station_transfer.cc point_match.cc)
