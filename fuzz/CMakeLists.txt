# libFuzzer targets (hostile input). Built only with -DMIXLAB_FUZZ=ON and clang; run
# them with scripts/fuzz, which configures build/fuzz with the flags below on every target so the
# libraries under test are instrumented for coverage and checked by ASan and UBSan:
#   -fsanitize=fuzzer-no-link,address,undefined (libraries), -fsanitize=fuzzer (the targets).
# Seed inputs are in fuzz/corpus/<target>/; see docs/reliability.md "Fuzzing" for how to run them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MIXLAB_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "or use scripts/fuzz")
endif()

# mixlab_add_fuzzer(NAME SOURCE LIBS...): one libFuzzer executable.
function(mixlab_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} mixlab_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

mixlab_add_fuzzer(fuzz_csv_column fuzz_csv_column.cpp mixlab_appkit)
mixlab_add_fuzzer(fuzz_materials fuzz_materials.cpp mixlab::dem)
mixlab_add_fuzzer(fuzz_image fuzz_image.cpp mixlab::dem)
mixlab_add_fuzzer(fuzz_json fuzz_json.cpp mixlab_appkit nlohmann_json::nlohmann_json)

add_custom_target(mixlab_fuzzers DEPENDS fuzz_csv_column fuzz_materials fuzz_image fuzz_json)
