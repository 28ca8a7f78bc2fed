# Tests of the DEM engine. Analytic checks first (collision, lattice modulus, bond and
# slip thresholds, Newton's third law, energy), then determinism (renumbering, threads), then I/O
# and checkpoints.
mixlab_add_test(test_dem_engine
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/engine/helpers.cpp
    ${CMAKE_CURRENT_LIST_DIR}/engine/test_laws.cpp
    ${CMAKE_CURRENT_LIST_DIR}/engine/test_analytic.cpp
    ${CMAKE_CURRENT_LIST_DIR}/engine/test_energy.cpp
    ${CMAKE_CURRENT_LIST_DIR}/engine/test_determinism.cpp
    ${CMAKE_CURRENT_LIST_DIR}/engine/test_walls.cpp
    ${CMAKE_CURRENT_LIST_DIR}/engine/test_io.cpp
    ${CMAKE_CURRENT_LIST_DIR}/engine/test_checkpoint.cpp
  LIBS mixlab::dem OpenMP::OpenMP_CXX)
