# The HTML report: one self-contained page per report folder, built from the
# folder's files (report_page.h), with one section builder per study type.
target_sources(posebudget_core PRIVATE csv_table.cc report_context.cc report_page.cc
  run_sections.cc budget_sections.cc layout_sections.cc sweep_sections.cc generic_sections.cc
  forest_chart.cc scenario_sections.cc layout_optimisation_sections.cc allocation_sections.cc
  inputs_section.cc capability_section.cc)

# The vendored chart library (third_party/vega/), compiled into the binary so
# that it alone writes a page that needs no network.
set(vega_dir ${PROJECT_SOURCE_DIR}/third_party/vega)
set(vega_files ${vega_dir}/vega.min.js ${vega_dir}/vega-lite.min.js ${vega_dir}/vega-embed.min.js)
set(embedded_cc ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_files.cc)
add_custom_command(
  OUTPUT ${embedded_cc}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${embedded_cc} "-DFILES=${vega_files}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${vega_files} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the chart library (third_party/vega)"
  VERBATIM)
add_library(posebudget_chart_library STATIC ${embedded_cc})
target_include_directories(posebudget_chart_library PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_features(posebudget_chart_library PRIVATE cxx_std_17)
target_link_libraries(posebudget_core PRIVATE posebudget_chart_library)
