# SPDX-License-Identifier: MIT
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

# pkg-config's OpenImageIO: Debian's CMake target names /usr/include/opencv4,
# which nothing installs.
# PNG is written with libpng; OpenImageIO (TIFF, EXR, reading images) is only
# in a dlopen()ed module, and the module only in a build that has it: AUTO
# builds it when libopenimageio-dev is installed (some 270 packages, which
# make demo does without); OFF: never; ON: required. Without it, vrc says so
# where an image needs it. The tests need it.
find_package(PkgConfig REQUIRED)
set(VRC_WITH_OIIO AUTO CACHE STRING "build the OpenImageIO image module: AUTO, ON or OFF")
if(VRC_WITH_OIIO STREQUAL "AUTO")
  pkg_check_modules(OIIO IMPORTED_TARGET OpenImageIO)
  set(VRC_HAVE_OIIO ${OIIO_FOUND})
elseif(VRC_WITH_OIIO)
  pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
  set(VRC_HAVE_OIIO ON)
else()
  set(VRC_HAVE_OIIO OFF)
endif()
if(VRC_HAVE_OIIO)
  message(STATUS "vrc: with the OpenImageIO image module (OpenImageIO ${OIIO_VERSION})")
else()
  message(STATUS "vrc: without the OpenImageIO image module (PNG only; install "
                 "libopenimageio-dev, or make deps, for TIFF, EXR and image input)")
endif()
find_package(PNG REQUIRED)

# What is built beyond the command and its libraries. The tests need
# GoogleTest and OpenImageIO (and the browser test Chromium and npm); on by
# default when both are installed, and `make test` turns them on. The viewer is
# `vrc serve` and needs cpp-httplib.
find_package(GTest QUIET)
set(_vrc_tests_default OFF)
if(GTest_FOUND AND VRC_HAVE_OIIO)
  set(_vrc_tests_default ON)
endif()
option(VRC_BUILD_TESTS "build the test suites (GoogleTest) and register them with CTest"
       ${_vrc_tests_default})
if(VRC_BUILD_TESTS AND NOT VRC_HAVE_OIIO)
  message(FATAL_ERROR "the tests need OpenImageIO (libopenimageio-dev; make deps), "
                      "or -DVRC_BUILD_TESTS=OFF")
endif()
option(VRC_BUILD_VIEWER "build the web viewer, vrc serve (cpp-httplib)" ON)
# The Python module `vrc` (host/python/, pybind11): on by default when
# pybind11 is installed (Debian's pybind11-dev and python3-dev).
# Debian's python3 (/usr/bin) is the one python3-dev and python3-numpy are
# for; a pyenv or venv python3 first on PATH has neither. Another one:
# -DPython_EXECUTABLE=PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
option(VRC_BUILD_PYTHON "build the Python module vrc (pybind11)" ${pybind11_FOUND})
if(VRC_BUILD_PYTHON AND NOT pybind11_FOUND)
  find_package(pybind11 CONFIG REQUIRED)
endif()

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
# A list that changed: every verilate() runs Verilator through a guard that
# stops a build whose list of Verilated sources is stale (it would link a
# model of two versions) before it compiles, so that the next build
# reconfigures (cmake/verilator_guard.sh.in). VRC_VERILATOR_REAL_BIN is the
# Verilator itself.
set(VRC_VERILATOR_REAL_BIN "${VERILATOR_BIN}")
set(VRC_RELIST_MARK "${CMAKE_BINARY_DIR}/.vrc_relist")
configure_file(cmake/verilator_guard.sh.in ${CMAKE_BINARY_DIR}/vrc_verilator_guard.sh
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                WORLD_READ WORLD_EXECUTE @ONLY)
set(VERILATOR_BIN "${CMAKE_BINARY_DIR}/vrc_verilator_guard.sh")
find_package(PkgConfig REQUIRED)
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
# include/vrc/ (headers rooted as in the tree), lib/cmake/vrc/, share/vrc/,
# lib/python3/dist-packages/ (the Python module).
include(GNUInstallDirs)
set(VRC_INSTALL_PKGLIBDIR ${CMAKE_INSTALL_LIBDIR}/vrc)
set(VRC_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/vrc)
set(VRC_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/vrc)
set(VRC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/vrc)
# The Python module: Debian's python3 reads /usr/lib/python3/dist-packages
# (the .deb's place); a /usr/local install wants lib/python3.11/dist-packages
# or PYTHONPATH.
set(VRC_INSTALL_PYTHONDIR lib/python3/dist-packages CACHE STRING
    "where cmake --install puts the Python module, relative to the prefix")
# Includes are rooted at the repository's top (#include "host/core/volume.h");
# the libraries carry that path themselves (vrc_core, vrc_regmap), for the
# build tree and for an installed package.
set(VRC_INCLUDE_INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${VRC_INSTALL_INCLUDEDIR}>)

# The Python module is a shared object that links every static library of
# the tree (the Verilated models and their runtime too): all of them are
# compiled as position-independent code then. -fno-semantic-interposition
# keeps -fPIC code as free to inline within a file as the -fPIE default.
if(VRC_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-fno-semantic-interposition VRC_HAVE_NO_INTERPOSITION)
  if(VRC_HAVE_NO_INTERPOSITION)
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-semantic-interposition>)
  endif()
endif()

add_subdirectory(rtl)
add_subdirectory(sim)
add_subdirectory(sim/systemc)
add_subdirectory(host)
include(cmake/install.cmake)
# The real volumes by content hash (make data; the data tests read them).
include(cmake/data.cmake)

if(VRC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
message(STATUS "vrc: tests ${VRC_BUILD_TESTS}, viewer ${VRC_BUILD_VIEWER}")
if(VRC_BUILD_PYTHON)
  message(STATUS "vrc: Python module for Python ${Python_VERSION} (pybind11 ${pybind11_VERSION})")
elseif(pybind11_FOUND)
  message(STATUS "vrc: no Python module (VRC_BUILD_PYTHON is OFF)")
else()
  message(STATUS "vrc: no Python module (install pybind11-dev python3-dev, or "
                 "scripts/install-deps.sh, for it)")
endif()
