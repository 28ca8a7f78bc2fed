# apps/: the `mixlab` program. Only code here prints and decides exit codes.
add_subdirectory(sweep)  # mixlab::sweep, the sweep runner (docs/sweep.md)

# appkit: what every subcommand needs at the edge (CSV input, atomic output files, figures, JSON).
add_library(mixlab_appkit
  appkit/csv_column.cpp
  appkit/atomic_file.cpp
  appkit/plot.cpp
  appkit/run_info.cpp
  appkit/html.cpp
  appkit/stop_signals.cpp
  appkit/limits.cpp
  appkit/output_folder.cpp
)
target_include_directories(mixlab_appkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(mixlab_appkit SYSTEM PRIVATE ${FCCP_INCLUDE_DIR})
target_compile_definitions(mixlab_appkit PRIVATE CSV_IO_NO_THREAD)
# fast-cpp-csv-parser's error classes strncpy file names into a fixed buffer by design; GCC 12
# reports it once inlined into our code even though the header is a system include.
set_source_files_properties(appkit/csv_column.cpp PROPERTIES COMPILE_OPTIONS -Wno-stringop-truncation)
target_compile_definitions(mixlab_appkit PUBLIC
  MIXLAB_DATA_DIR="${PROJECT_SOURCE_DIR}/data" MIXLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(mixlab_appkit PUBLIC nlohmann_json::nlohmann_json fmt::fmt PRIVATE mixlab_warnings)

# workflows: DEM-versus-analytic verification and its report (issue 7); talks to the modules
# through their public headers only.
add_subdirectory(workflows)

# analyses: internal forces, strength variability, aggregate blending, crack patterns (issue 6);
# the CLI is cmd_analyses.cpp (forces, variability, blend, cracks; docs/analyses.md).
add_subdirectory(analyses)

add_executable(mixlab
  main.cpp
  # distribution fitting (stats)
  cmd_fit.cpp
  fit_output.cpp
  bench_fit.cpp
  # force PDF and crushing probability (prob)
  cmd_prob.cpp
  # DEM engine and lab tests (dem)
  cmd_dem.cpp
  cmd_dem_bench.cpp
  cmd_specimen.cpp
  # virtual lab tests and calibration on specimens (dem lab)
  cmd_lab.cpp
  cmd_lab_calibrate.cpp
  cmd_lab_bench.cpp
  # workflows that combine the modules: verify, report, demo (apps/workflows)
  cmd_verify.cpp
  cmd_demo.cpp
  # mixture analyses: forces, variability, blend, cracks (apps/analyses, sweeps via apps/sweep)
  cmd_analyses.cpp
)
target_link_libraries(mixlab PRIVATE mixlab_appkit mixlab_workflows mixlab::stats mixlab::prob
                                     mixlab::dem CLI11::CLI11 mixlab_warnings)
target_link_libraries(mixlab PRIVATE mixlab_analyses mixlab::sweep)
