# Tests of the virtual lab: specimen models, protocols, failure modes, rate study; the
# [cli] cases run the built mixlab binary (MIXLAB_EXE) for exit codes and error lines.
mixlab_add_test(test_dem_lab
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/lab/test_specimen_model.cpp
    ${CMAKE_CURRENT_LIST_DIR}/lab/test_protocol.cpp
    ${CMAKE_CURRENT_LIST_DIR}/lab/test_lab_cli.cpp
    ${PROJECT_SOURCE_DIR}/tests/cli/cli_runner.cpp
  LIBS mixlab::dem)
target_include_directories(test_dem_lab PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(test_dem_lab PRIVATE MIXLAB_EXE="$<TARGET_FILE:mixlab>")
add_dependencies(test_dem_lab mixlab)

# The calibration searches (closed-form responses, 2 mm DEM cores) and `mixlab calibrate` exit codes.
mixlab_add_test(test_dem_calibration
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/lab/test_calibration.cpp
    ${PROJECT_SOURCE_DIR}/tests/cli/cli_runner.cpp
  LIBS mixlab::dem)
target_include_directories(test_dem_calibration PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(test_dem_calibration PRIVATE MIXLAB_EXE="$<TARGET_FILE:mixlab>")
add_dependencies(test_dem_calibration mixlab)
