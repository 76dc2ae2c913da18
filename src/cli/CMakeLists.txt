add_executable(posebudget main.cc match_command.cc tracker_fit_command.cc run_command.cc report_command.cc interrupt.cc progress.cc)
target_link_libraries(posebudget PRIVATE posebudget_core posebudget_warnings CLI11::CLI11
                      OpenMP::OpenMP_CXX)
# The README and scripts call build/posebudget.
set_target_properties(posebudget PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
