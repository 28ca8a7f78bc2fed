cmake_minimum_required(VERSION 3.25)
project(mixlab VERSION 0.1.0 LANGUAGES CXX)

# Tests are on by default only when mixlab is the top-level project.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MIXLAB_TOP_LEVEL ON)
else()
  set(MIXLAB_TOP_LEVEL OFF)
endif()
option(MIXLAB_BUILD_TESTS "Build the Catch2 test suite" ${MIXLAB_TOP_LEVEL})
# Off by default in a sanitizer build: python3 cannot load such a module without preloading the
# sanitizer's runtime.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(MIXLAB_PYTHON_DEFAULT OFF)
else()
  set(MIXLAB_PYTHON_DEFAULT ON)
endif()
option(MIXLAB_BUILD_PYTHON "Build the Python module mixlab (pybind11) into <build>/python"
       ${MIXLAB_PYTHON_DEFAULT})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries are static and also linked into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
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
if(MIXLAB_BUILD_PYTHON)
  # Here, not in apps/python, so that tests/python sees the interpreter too.
  # Debian's interpreter, whose numpy and pytest scripts/setup.sh installs, unless one is named
  # (-DPython3_EXECUTABLE=...): not a python3 that comes first on PATH from pyenv or conda.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the module and its tests")
  endif()
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG REQUIRED)
endif()

# Warnings for our own targets only.
add_library(mixlab_warnings INTERFACE)
target_compile_options(mixlab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                 -Wno-sign-conversion)

add_subdirectory(stats)
add_subdirectory(prob)
add_subdirectory(dem)
add_subdirectory(apps)

# cmake --install BUILD --prefix P: P/bin/mixlab, the shipped data under P/share/mixlab (the
# program finds it relative to its own file, apps/appkit/run_info.h), the Python module under
# P/${MIXLAB_PYTHON_INSTALL_DIR} (docs/install.md).
include(GNUInstallDirs)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mixlab)
# The image codec module, which mixlab_dem dlopen()s by the build tree's path unless
# MIXLAB_IMAGE_CODEC names another: the installed program points it here (apps/main.cpp).
install(TARGETS mixlab_image_codec LIBRARY DESTINATION lib/mixlab)

if(MIXLAB_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 REQUIRED)
  include(Catch)
  add_subdirectory(tests)
endif()

if(MIXLAB_FUZZ)
  add_subdirectory(fuzz)
endif()
