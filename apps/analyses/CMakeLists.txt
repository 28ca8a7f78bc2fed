# mixlab_analyses: the mixture analyses (internal forces, strength variability, aggregate
# blending, crack patterns) as functions of DEM models and snapshots. Talks to dem and stats through
# their public headers; never prints. The CLI is apps/cmd_analyses.cpp (docs/analyses.md).
add_library(mixlab_analyses
  src/forces.cpp
  src/strength_field.cpp
  src/cracks.cpp
  src/blend_chart.cpp
)
target_include_directories(mixlab_analyses PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mixlab_analyses
  PUBLIC mixlab::stats mixlab::dem
  PRIVATE fmt::fmt mixlab_warnings)
