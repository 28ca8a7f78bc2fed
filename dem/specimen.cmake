# Specimens: phase rasters from images and gradations, and the disk seeds the engine consumes.
# Independent of the engine (nothing here includes the engine's headers).
set(MIXLAB_DEM_SPECIMEN_SOURCES
  src/specimen/raster.cpp
  src/specimen/geometry.cpp
  src/specimen/gradation.cpp
  src/specimen/image.cpp
  src/specimen/synthetic.cpp
  src/specimen/encode.cpp
  src/specimen/codec.cpp
  src/specimen/mineral_cells.cpp
)
