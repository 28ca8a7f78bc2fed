# Hostile input: the bad-input table of every subcommand and the edge table (sizes, output places,
# numbers at the edge of double range, file-size limits and signals while writing), run through
# the built `mixlab`, and regression tests for what the fuzz targets (fuzz/) found. See
# docs/reliability.md.
mixlab_add_test(test_reliability
  SOURCES
    ../cli/cli_runner.cpp
    child_process.cpp
    refusal.cpp
    test_bad_csv.cpp
    test_bad_images.cpp
    test_bad_materials.cpp
    test_bad_options.cpp
    test_edge_inputs.cpp
    test_fuzz_regressions.cpp
  LIBS mixlab_appkit mixlab::dem nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs)
target_include_directories(test_reliability PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../cli)
target_include_directories(test_reliability SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(test_reliability PRIVATE MIXLAB_EXE="$<TARGET_FILE:mixlab>")
add_dependencies(test_reliability mixlab)

# Checkpoint and resume, through the built `mixlab` run as a child process (child_process.h):
#   test_resume      `mixlab dem ucs` killed (SIGKILL, SIGTERM) and resumed, outputs compared byte
#                    for byte with an uninterrupted run; damaged checkpoints refused.
#   test_lab_resume  the same for the loading run of `mixlab lab idt`, and other options on resume.
foreach(name test_resume test_lab_resume)
  mixlab_add_test(${name}
    SOURCES
      ../cli/cli_runner.cpp
      child_process.cpp
      ${name}.cpp
    LIBS mixlab::dem nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../cli)
  target_compile_definitions(${name} PRIVATE MIXLAB_EXE="$<TARGET_FILE:mixlab>")
  add_dependencies(${name} mixlab)
endforeach()
