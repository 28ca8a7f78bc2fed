# apps/: the `mixlab` program. Only code here prints and decides exit codes.
add_subdirectory(sweep)  # mixlab::sweep, the sweep runner (docs/sweep.md)

# appkit: what every subcommand needs at the edge (CSV input, atomic output files, figures, JSON).
add_library(mixlab_appkit
  appkit/csv_column.cpp
  appkit/atomic_file.cpp
  appkit/plot.cpp
  appkit/run_info.cpp
  appkit/presets.cpp
  appkit/mixture_defaults.cpp
  appkit/html.cpp
  appkit/stop_signals.cpp
  appkit/limits.cpp
  appkit/output_folder.cpp
  appkit/key_values.cpp
  appkit/number_list.cpp
  appkit/lattice_spec.cpp
  appkit/loading_options.cpp
)
target_include_directories(mixlab_appkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(mixlab_appkit SYSTEM PRIVATE ${FCCP_INCLUDE_DIR})
target_compile_definitions(mixlab_appkit PRIVATE CSV_IO_NO_THREAD)
# fast-cpp-csv-parser's error classes strncpy file names into a fixed buffer by design; GCC 12
# reports it once inlined into our code even though the header is a system include.
set_source_files_properties(appkit/csv_column.cpp PROPERTIES COMPILE_OPTIONS -Wno-stringop-truncation)
# The source tree's data/ is where a build-tree program finds its data; an installed one finds
# ../share/mixlab beside its own file first (appkit/run_info.h data_dir()).
target_compile_definitions(mixlab_appkit PUBLIC MIXLAB_VERSION="${PROJECT_VERSION}")
target_compile_definitions(mixlab_appkit PRIVATE MIXLAB_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                                  MIXLAB_BUILD_TREE="${PROJECT_BINARY_DIR}")
# mixlab::dem is public: appkit/lattice_spec.h returns the engine's LatticeSpec; CLI11 too:
# appkit/loading_options.h adds the loading options to a CLI::App.
target_link_libraries(mixlab_appkit PUBLIC nlohmann_json::nlohmann_json fmt::fmt mixlab::dem
                                           CLI11::CLI11
                      PRIVATE tomlplusplus::tomlplusplus ${CMAKE_DL_LIBS} mixlab_warnings)

# workflows: DEM-versus-analytic verification and its report; talks to the modules
# through their public headers only.
add_subdirectory(workflows)

# analyses: internal forces, strength variability, aggregate blending, crack patterns;
# the CLI is cmd_analyses.cpp (forces, variability, blend, cracks; docs/analyses.md).
add_subdirectory(analyses)

# reproduce: the seed's tables beside mixlab's, with verdicts; runs mixlab commands as steps.
add_subdirectory(reproduce)

# mixlab_commands: every subcommand (cmd_*.cpp), a library so that the program (main.cpp) and the
# Python module (python/) run the same code; documents.h is what the module calls.
add_library(mixlab_commands STATIC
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
  cmd_calibrate_shares.cpp
  cmd_lab_bench.cpp
  # workflows that combine the modules: verify, report, demo (apps/workflows)
  cmd_verify.cpp
  cmd_demo.cpp
  cmd_presets.cpp
  # mixture analyses: forces, variability, blend, cracks (apps/analyses, sweeps via apps/sweep)
  cmd_analyses.cpp
  # the reproduction report (apps/reproduce)
  cmd_reproduce.cpp
)
target_include_directories(mixlab_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mixlab_commands PUBLIC mixlab_appkit mixlab_workflows mixlab::stats mixlab::prob
                                             mixlab::dem CLI11::CLI11 mixlab_analyses mixlab::sweep
                                             mixlab_reproduce
                                      PRIVATE mixlab_warnings)

add_executable(mixlab main.cpp)
target_link_libraries(mixlab PRIVATE mixlab_commands mixlab_warnings)
install(TARGETS mixlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(MIXLAB_BUILD_PYTHON)
  add_subdirectory(python)
endif()
