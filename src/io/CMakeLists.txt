target_sources(posebudget_core PRIVATE number_format.cc csv.cc atomic_files.cc point_file.cc csv_columns.cc input_file.cc config_tree.cc sha256.cc json_writer.cc json_value.cc)
