# mixlab_workflows: verification of the fracture probability, DEM against analytic.
# Talks to stats, prob and dem through their public headers only; never prints (progress goes
# through a callback), the CLI in apps/cmd_verify.cpp decides what the user sees.
add_library(mixlab_workflows
  src/config.cpp
  src/compare.cpp
  src/verify.cpp
  src/report.cpp
  src/run.cpp
)
target_include_directories(mixlab_workflows PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mixlab_workflows
  PUBLIC mixlab::stats mixlab::prob mixlab::dem mixlab_appkit nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt mixlab_warnings)
