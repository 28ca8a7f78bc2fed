# mixlab_reproduce: the reproduction report. Plans the seed's studies as mixlab commands, runs them
# as child processes handed out by the sweep runner over threads or MPI ranks (jobs.h) and
# computes each section's verdict from their output folders (items.h); never prints. The CLI is apps/cmd_reproduce.cpp (docs/reproduce.md).
add_library(mixlab_reproduce
  src/item.cpp
  src/common.cpp
  src/plan.cpp
  src/jobs.cpp
  src/step_outputs.cpp
  src/chapter3.cpp
  src/chapter4.cpp
  src/chapter5.cpp
  src/chapter6.cpp
  src/items.cpp
  src/report.cpp
)
target_include_directories(mixlab_reproduce PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mixlab_reproduce
  PUBLIC mixlab_appkit nlohmann_json::nlohmann_json
  PRIVATE mixlab::sweep mixlab_analyses mixlab::stats mixlab::prob mixlab::dem tomlplusplus::tomlplusplus fmt::fmt mixlab_warnings)
