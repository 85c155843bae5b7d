# SPDX-License-Identifier: MIT
# The real volumes by content hash (CMake's ExternalData, as VTK and ITK keep
# their test data). The tree holds content links, tests/data/<folder>/<file>
# .sha256, each the sha256 of one file; `make data` (scripts/data.sh) builds
# the target vrc_data, which puts the files themselves in <build>/data/
# <folder>/<file>, the folder the data tests read (tests/host/test_util.h).
#
# Where the bytes come from, in order:
#   1. <build>/data-objects/SHA256/<hash>, the objects fetched before;
#   2. VRC_DATA_STORE/SHA256/<hash>, a local object store (../shared/data,
#      beside the clone, by default when it is there);
#   3. the public sources (cmake/data_public.cmake: the repositories the
#      volumes are published in, on GitHub).
# The store is read as a URL (file://), not listed among ExternalData's
# OBJECT_STORES: ExternalData takes an object it finds in an object store
# without hashing it, and hashes everything it fetches. So every byte from
# the store or the network is hashed before it enters <build>/data-objects,
# a file whose sha256 is not its name is refused (and deleted), and a
# failed, refused or interrupted fetch leaves no file under its name.
#
# vrc_data is not part of `all`: a clone with neither the store nor the
# network builds and tests all the same, its data tests skipped.
include(ExternalData)

set(_vrc_default_store "")
if(IS_DIRECTORY "${PROJECT_SOURCE_DIR}/../shared/data/SHA256")
  get_filename_component(_vrc_default_store "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
endif()
set(VRC_DATA_STORE "${_vrc_default_store}" CACHE PATH
    "a local object store of the real volumes (<store>/SHA256/<hash>); empty: none")
if(VRC_DATA_STORE AND NOT IS_ABSOLUTE "${VRC_DATA_STORE}")
  get_filename_component(_vrc_store_abs "${VRC_DATA_STORE}" ABSOLUTE BASE_DIR "${PROJECT_SOURCE_DIR}")
  set(VRC_DATA_STORE "${_vrc_store_abs}" CACHE PATH
      "a local object store of the real volumes (<store>/SHA256/<hash>); empty: none" FORCE)
endif()
option(VRC_DATA_PUBLIC "fetch the real volumes from their public sources when the store has not got them" ON)

include(${CMAKE_CURRENT_LIST_DIR}/data_target.cmake)

vrc_data_target(vrc_data "${PROJECT_SOURCE_DIR}/tests/data" EXCLUDE pictures)
# The volumes only docs/img's pictures use (tests/data/pictures/): fetched
# by make data beside the others, but no test reads them, and make data
# does not fail without them.
vrc_data_target(vrc_data_pictures "${PROJECT_SOURCE_DIR}/tests/data/pictures"
                BINARY "${CMAKE_BINARY_DIR}/data/pictures" MANIFEST manifest_pictures.sha256)
if(VRC_DATA_STORE)
  message(STATUS "vrc: real volumes (make data) from ${VRC_DATA_STORE}, else their public sources")
else()
  message(STATUS "vrc: real volumes (make data) from their public sources (no VRC_DATA_STORE)")
endif()
