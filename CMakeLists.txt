cmake_minimum_required(VERSION 3.21)
project(Sorter VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Machine-vision fruit-sorting cell: operator application")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SORTER_WERROR "Treat compiler warnings as errors" OFF)
option(SORTER_BUILD_TESTS "Build the Qt Test executables" ON)
option(SORTER_BUILD_BENCH "Build sorter-bench (Google Benchmark)" ON)

find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Test)
qt_standard_project_setup()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d imgcodecs videoio)

# Project-wide warning flags, applied per target so that third-party code is not affected.
add_library(sorter_warnings INTERFACE)
target_compile_options(sorter_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${SORTER_WERROR}>:-Werror>)

add_subdirectory(core)
add_subdirectory(calibration)
add_subdirectory(ui)
add_subdirectory(app)

if(SORTER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SORTER_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(packaging/Packaging.cmake)
