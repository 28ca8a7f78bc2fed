# One Catch2 executable per module; every TEST_CASE becomes a CTest test (catch_discover_tests).
# Tests tagged [slow] get the CTest label `slow` and are left out of the default ./run-tests.
# Tests tagged [long] stay in it but are scheduled first (see below).
# Tests tagged [mpi] (they launch programs under mpirun) get the label `mpi`, so that
# `./run-tests --sanitize` can run them without leak detection (Open MPI's plugins leak at exit and
# are unloaded before LeakSanitizer reports, so their leaks cannot be suppressed by name).
# Catch2's main() comes prebuilt with Debian's libcatch2-dev (libCatch2WithMain.a): compiling it
# from the single header took 31 s of CPU in every build (g++ -O3).
add_library(mixlab_catch_main INTERFACE)
target_link_libraries(mixlab_catch_main INTERFACE Catch2::Catch2WithMain)
target_compile_definitions(mixlab_catch_main INTERFACE
  MIXLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# mixlab_add_test(NAME SOURCES... LIBS ...): a Catch2 executable whose cases are discovered.
function(mixlab_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mixlab_catch_main ${ARG_LIBS} mixlab_warnings)
  # The test files themselves at -O1 in a Release build: they set up cases and compare results,
  # the work is in the -O3 libraries they link. g++ compiles them in 0.5-0.6 x the time of -O3
  # (test_distribution.cpp 8.5 -> 4.4 s, test_analyses_cli.cpp 12.8 -> 7.1 s); the bits of what
  # they compute do not change (no fast-math, no FMA on x86-64's baseline).
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  # --warn NoTests: a ctest entry that selects no case fails instead of passing with "No tests
  # ran". Such an entry came from a case name with an unbalanced ']' ("(0, 1]"): CMake does not
  # split a list at ';' inside unbalanced brackets, so discovery merged that case and the ones
  # listed after it into one entry, whose name matched none of them.
  catch_discover_tests(${name} TEST_SPEC "~[slow]~[mpi]~[long]" TEST_PREFIX "${name}: "
                       EXTRA_ARGS --warn NoTests)
  # [long]: a default test of several seconds, started first (CTest runs tests in descending
  # COST when it has no timings of its own, as in a clean clone), so that `ctest --parallel 2`
  # does not end with one core idle while the other finishes a 30 s test.
  catch_discover_tests(${name} TEST_SPEC "[long]~[slow]~[mpi]" TEST_PREFIX "${name}: "
                       EXTRA_ARGS --warn NoTests PROPERTIES COST 1000)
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
add_subdirectory(reproduce)
add_subdirectory(headers)
if(MIXLAB_BUILD_PYTHON)
  add_subdirectory(python)
endif()
