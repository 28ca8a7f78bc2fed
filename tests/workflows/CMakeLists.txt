# Tests of apps/workflows: comparison arithmetic on hand-made curves, config errors,
# the pipeline end to end on a coarse specimen, report rebuild, and the CLI's exit codes.
mixlab_add_test(test_workflows
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/test_compare.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_config.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_pipeline.cpp
    ${PROJECT_SOURCE_DIR}/tests/cli/cli_runner.cpp
  LIBS mixlab_workflows)
target_include_directories(test_workflows PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(test_workflows PRIVATE MIXLAB_EXE="$<TARGET_FILE:mixlab>")
add_dependencies(test_workflows mixlab)
