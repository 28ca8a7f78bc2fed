# One Catch2 executable per module; every TEST_CASE becomes a CTest test (catch_discover_tests).
# Tests tagged [slow] get the CTest label `slow` and are left out of the default ./run-tests.
# Tests tagged [mpi] (they launch programs under mpirun) get the label `mpi`, so that
# `./run-tests --sanitize` can run them without leak detection (Open MPI's plugins leak at exit and
# are unloaded before LeakSanitizer reports, so their leaks cannot be suppressed by name).
add_library(mixlab_catch_main STATIC catch_main.cpp)
target_link_libraries(mixlab_catch_main PUBLIC Catch2::Catch2)
target_compile_definitions(mixlab_catch_main PUBLIC
  MIXLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# mixlab_add_test(NAME SOURCES... LIBS ...): a Catch2 executable whose cases are discovered.
function(mixlab_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mixlab_catch_main ${ARG_LIBS} mixlab_warnings)
  # --warn NoTests: a ctest entry that selects no case fails instead of passing with "No tests
  # ran". Such an entry came from a case name with an unbalanced ']' ("(0, 1]"): CMake does not
  # split a list at ';' inside unbalanced brackets, so discovery merged that case and the ones
  # listed after it into one entry, whose name matched none of them.
  catch_discover_tests(${name} TEST_SPEC "~[slow]~[mpi]" TEST_PREFIX "${name}: "
                       EXTRA_ARGS --warn NoTests)
  catch_discover_tests(${name} TEST_SPEC "[mpi]~[slow]" TEST_PREFIX "${name}: "
                       EXTRA_ARGS --warn NoTests PROPERTIES LABELS mpi)
  catch_discover_tests(${name} TEST_SPEC "[slow]" TEST_PREFIX "${name}: "
                       EXTRA_ARGS --warn NoTests PROPERTIES LABELS slow)
endfunction()

add_subdirectory(stats)
add_subdirectory(prob)
add_subdirectory(dem)
add_subdirectory(cli)
add_subdirectory(sweep)
add_subdirectory(reliability)
add_subdirectory(workflows)
add_subdirectory(analyses)
