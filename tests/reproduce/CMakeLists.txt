# Tests of apps/reproduce: the step runner (child processes, resume, failures) with a stand-in
# program, each section's verdict rule on hand-made step outputs, the report's files; the whole
# quick report, a kill and --resume, and its page in headless Chromium are [slow]; three steps
# under mpirun -np 2 are [mpi].
mixlab_add_test(test_reproduce
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/test_runner.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_items.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_reproduce_run.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_readme_status.cpp
    ${PROJECT_SOURCE_DIR}/tests/cli/cli_runner.cpp
  LIBS mixlab_reproduce mixlab_appkit mixlab::dem fmt::fmt)
target_include_directories(test_reproduce PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(test_reproduce PRIVATE MIXLAB_EXE="$<TARGET_FILE:mixlab>"
                                                   MIXLAB_DATA="${PROJECT_SOURCE_DIR}/data"
                                                   MIXLAB_SOURCE="${PROJECT_SOURCE_DIR}"
                                                   MIXLAB_MPIEXEC="${MIXLAB_MPIEXEC}")
add_dependencies(test_reproduce mixlab)
