cmake_minimum_required(VERSION 3.25)
project(mixlab VERSION 0.1.0 LANGUAGES CXX)

# Tests are on by default only when mixlab is the top-level project.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MIXLAB_TOP_LEVEL ON)
else()
  set(MIXLAB_TOP_LEVEL OFF)
endif()
option(MIXLAB_BUILD_TESTS "Build the Catch2 test suite" ${MIXLAB_TOP_LEVEL})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Dependencies: Debian 12 packages (see docs/design.md "Architecture" and scripts/setup.sh).
find_package(Boost 1.74 REQUIRED)
find_package(GSL REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PNG REQUIRED)  # libpng: PNG decoded with our own error handlers (dem/src/specimen/codec_module.cpp)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED)
find_package(SQLite3 REQUIRED)
find_path(FCCP_INCLUDE_DIR csv.h PATH_SUFFIXES libfccp REQUIRED)
find_package(Threads REQUIRED)

# Warnings for our own targets only.
add_library(mixlab_warnings INTERFACE)
target_compile_options(mixlab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                 -Wno-sign-conversion)

add_subdirectory(stats)
add_subdirectory(prob)
add_subdirectory(dem)
add_subdirectory(apps)

if(MIXLAB_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 REQUIRED)
  include(Catch)
  add_subdirectory(tests)
endif()

if(MIXLAB_FUZZ)
  add_subdirectory(fuzz)
endif()
