# Virtual lab: specimen rasters to models, the UCS / Brazilian / IDT protocols, failure
# modes, the calibration searches and the crack-shares grid. Built on the engine's public
# headers only.
set(MIXLAB_DEM_LAB_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/src/lab/specimen_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/lab/failure.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/lab/protocol.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/lab/calibration.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/lab/crack_shares.cpp
)
