# Tests of the specimen part of mixlab::dem (phase rasters, images, gradations, synthesis).
mixlab_add_test(test_dem_specimen
  SOURCES
    specimen/test_raster.cpp
    specimen/test_image.cpp
    specimen/test_gradation.cpp
    specimen/test_synthetic.cpp
    specimen/test_mineral_cells.cpp
  LIBS mixlab::dem opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(test_dem_specimen SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
