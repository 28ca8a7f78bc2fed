# mixlab::dem: the 2D bonded-disk engine, specimens, lab protocols, measurements.
# Source lists live beside this file, one per part, so the parts can grow independently:
#   engine.cmake    MIXLAB_DEM_ENGINE_SOURCES    (disks, contacts, laws, walls, integrator, output)
#   specimen.cmake  MIXLAB_DEM_SPECIMEN_SOURCES  (phase rasters from images and gradations)
#   lab.cmake       MIXLAB_DEM_LAB_SOURCES       (specimen models, UCS / Brazilian / IDT protocols,
#                                                 calibration)
include(${CMAKE_CURRENT_SOURCE_DIR}/engine.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/specimen.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/lab.cmake)
add_library(mixlab_dem src/version.cpp ${MIXLAB_DEM_ENGINE_SOURCES} ${MIXLAB_DEM_SPECIMEN_SOURCES}
            ${MIXLAB_DEM_LAB_SOURCES})
add_library(mixlab::dem ALIAS mixlab_dem)
target_include_directories(mixlab_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mixlab_dem PUBLIC Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus
                      opencv_core opencv_imgproc ${CMAKE_DL_LIBS} mixlab_warnings)
target_include_directories(mixlab_dem SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# OpenCV's image codecs in a module loaded on first use (src/specimen/codec.h says why: linking
# libopencv_imgcodecs costs every process ~0.15 s of start-up).
add_library(mixlab_image_codec MODULE src/specimen/codec_module.cpp)
target_link_libraries(mixlab_image_codec PRIVATE opencv_core opencv_imgcodecs PNG::PNG mixlab_warnings)
target_include_directories(mixlab_image_codec SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(mixlab_dem mixlab_image_codec)
target_compile_definitions(mixlab_dem PRIVATE
  MIXLAB_IMAGE_CODEC_MODULE="$<TARGET_FILE:mixlab_image_codec>")
