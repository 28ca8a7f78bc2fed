# Tests of apps/analyses: force statistics, strength fields, crack counts and summaries on
# hand-made models and snapshots; crack counts against the engine on a coarse synthetic IDT; the
# CLI (a small blend sweep, resume, bad input). The full 4 x 11 x 9 blend sweep is [slow].
mixlab_add_test(test_analyses
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/test_forces.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_strength_field.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_cracks.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_analyses_cli.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_seed_effects.cpp
    ${PROJECT_SOURCE_DIR}/tests/cli/cli_runner.cpp
  LIBS mixlab_analyses mixlab::sweep)
target_include_directories(test_analyses PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(test_analyses PRIVATE MIXLAB_EXE="$<TARGET_FILE:mixlab>"
                                                  MIXLAB_MPIEXEC_PATH="${MIXLAB_MPIEXEC}")
add_dependencies(test_analyses mixlab)
