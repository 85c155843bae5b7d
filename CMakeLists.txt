cmake_minimum_required(VERSION 3.25)
project(vrc VERSION 0.5.0 LANGUAGES C CXX)

# Debian's libsystemc is built as C++17; the whole project stays on it.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# ccache, when installed, shares compiled objects between build folders.
find_program(VRC_CCACHE ccache)
if(VRC_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${VRC_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${VRC_CCACHE})
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# What is built beyond the command and its libraries. The tests need
# GoogleTest (and the browser test Chromium and npm); on by default when
# GoogleTest is installed, and `make test` turns them on. The viewer is
# `vrc serve` and needs cpp-httplib.
find_package(GTest QUIET)
option(VRC_BUILD_TESTS "build the test suites (GoogleTest) and register them with CTest"
       ${GTest_FOUND})
option(VRC_BUILD_VIEWER "build the web viewer, vrc serve (cpp-httplib)" ON)

# Accumulator widths to verilate, one model each.
set(VRC_RTL_WIDTHS 8 9 10 11 12 13 14 15 16 CACHE STRING "RTL widths to build")

find_package(Threads REQUIRED)
# The oldest Verilator vrc builds and passes its tests with (Debian 12's);
# 5.050 is tested too (make compat, docs/VERILATOR.md). Another one is found
# through -Dverilator_DIR=DIR or the VERILATOR_ROOT environment variable.
set(VRC_MIN_VERILATOR 5.006)
find_package(verilator REQUIRED HINTS $ENV{VERILATOR_ROOT} /usr/share/verilator)
if(verilator_VERSION VERSION_LESS VRC_MIN_VERILATOR)
  message(FATAL_ERROR "vrc needs Verilator ${VRC_MIN_VERILATOR} or newer; "
                      "the one found (${verilator_DIR}) is ${verilator_VERSION}")
endif()
message(STATUS "vrc: Verilator ${verilator_VERSION} (${verilator_DIR})")
find_package(PkgConfig REQUIRED)
# pkg-config's OpenImageIO: Debian's CMake target names /usr/include/opencv4,
# which nothing installs.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# PNG is written with libpng; OpenImageIO is only in a dlopen()ed module.
find_package(PNG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
# MPI (Open MPI from Debian): `mpirun -n N vrc render ...` splits a render by
# rows across the ranks. AUTO: with MPI when it is installed; OFF: every
# command but the split runs, each process alone.
set(VRC_WITH_MPI AUTO CACHE STRING "build with MPI: AUTO, ON or OFF")
if(VRC_WITH_MPI STREQUAL "AUTO")
  find_package(MPI COMPONENTS CXX)
  set(VRC_WITH_MPI ${MPI_CXX_FOUND})
elseif(VRC_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
if(VRC_WITH_MPI)
  message(STATUS "vrc: with MPI ${MPI_CXX_VERSION} (mpirun -n N vrc render)")
else()
  message(STATUS "vrc: without MPI (install openmpi-bin libopenmpi-dev, or "
                 "scripts/install-deps.sh, for mpirun -n N vrc render)")
endif()
if(VRC_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

# Warnings as errors on the project's own code (not on Verilator's output).
function(vrc_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

# Where the installed files go (docs/ARCHITECTURE.md, README.md "Install"):
# bin/vrc, lib/vrc/ (the OpenImageIO module, the static libraries),
# include/vrc/ (headers rooted as in the tree), lib/cmake/vrc/, share/vrc/.
include(GNUInstallDirs)
set(VRC_INSTALL_PKGLIBDIR ${CMAKE_INSTALL_LIBDIR}/vrc)
set(VRC_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/vrc)
set(VRC_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/vrc)
set(VRC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/vrc)
# Includes are rooted at the repository's top (#include "host/core/volume.h");
# the libraries carry that path themselves (vrc_core, vrc_regmap), for the
# build tree and for an installed package.
set(VRC_INCLUDE_INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${VRC_INSTALL_INCLUDEDIR}>)

add_subdirectory(rtl)
add_subdirectory(sim)
add_subdirectory(sim/systemc)
add_subdirectory(host)
include(cmake/install.cmake)

if(VRC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
message(STATUS "vrc: tests ${VRC_BUILD_TESTS}, viewer ${VRC_BUILD_VIEWER}")
