# End-to-end tests of the `mixlab` program and unit tests of apps/appkit.
mixlab_add_test(test_cli
  SOURCES
    cli_runner.cpp
    test_csv_column.cpp
    test_csv_writer.cpp
    test_atomic_file.cpp
    test_fit_cli.cpp
    test_plot.cpp
    test_output_folder.cpp
    test_key_values.cpp
    test_loading_options.cpp
  LIBS mixlab_appkit nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(test_cli PRIVATE MIXLAB_EXE="$<TARGET_FILE:mixlab>")
add_dependencies(test_cli mixlab)
