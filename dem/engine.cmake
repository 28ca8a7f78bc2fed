# Sources of the DEM engine: model, contact laws, simulation loop, measurements, output,
# the square-lattice specimen, the TOML materials format and checkpoints.
set(MIXLAB_DEM_ENGINE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/src/types.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/simulation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/lattice.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/materials.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/output.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/atomic_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/benchmark.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/checkpoint.cpp
)
