# SPDX-License-Identifier: MIT
# ExternalData's custom fetch (URL template ExternalDataCustomScript://
# vrcpublic/SHA256/<hash>, cmake/data.cmake): the public sources of the real
# volumes are repositories, addressed by path, not by hash; this table maps
# each hash to its file's raw URL (../shared/data/README.md names them), or
# to `deb:PACKAGE=VERSION:MEMBER`, a file inside a Debian package, which
# `apt-get download` fetches (no root needed) and dpkg-deb unpacks.
# ExternalData hashes what arrives and refuses it if it is not <hash>.
#
# In: ExternalData_CUSTOM_LOCATION (SHA256/<hash>), ExternalData_CUSTOM_FILE
# (a temporary name in the object store). Out: ExternalData_CUSTOM_ERROR when
# the file could not be had. Once one source is unreachable, the other files
# are not tried (a marker beside the object store, which scripts/data.sh
# removes at its start): a machine without network waits once, not six times.
set(_voreen "https://raw.githubusercontent.com/bilgili/Voreen/HEAD/resource/volumes")
set(_inviwo "https://raw.githubusercontent.com/r-englund/CLAtest/HEAD/tests/volumes")
set(_vrc_public_83e5e0a9d0216620b73ed4ad00c2a43989cb53c2a0ae51019daaa4dd51945ce2 "${_voreen}/walnut.raw")
set(_vrc_public_da482f49a029d0e0ab6fb7459c8eb2248805f9f5c410c170eabf51bb4afb456b "${_voreen}/walnut.vvd")
set(_vrc_public_6fe2992a994f6150d7300c3c5a143ba9e8aa4bb9f38c77ce0d9b512ebd286c60 "${_voreen}/nucleon.raw")
set(_vrc_public_b259e8a9718ce03ef3389592c1b6ee4ac8695d3e034713496ca30ec754a8b84b "${_voreen}/nucleon.nrrd")
set(_vrc_public_5b7e638c62f1aa74e16ddc59b4985273493d9aa2fb55e4862fa21770d67eac80 "${_inviwo}/hydrogenatom.raw")
set(_vrc_public_6441472f9d319fdca13cb18feb40bad4681bd338a104c0624451c6206f245d75 "${_inviwo}/hydrogenatom.dat")
# The picture volumes (tests/data/pictures/): Colin 27, the MNI's
# single-subject template, as MRIcron's Debian package ships it.
set(_vrc_public_a009051127f64dc3dd554d5f5b589870ea72106d9642c21b4e7093e478cfc309
    "deb:mricron-data=1.2.20211006+dfsg-4:./usr/share/mricron/templates/ch2.nii.gz")
# A CT angiogram of a stented abdominal aorta, as imageio's Debian package
# ships it among its standard images (a NumPy .npz, docs/DATA.md).
set(_vrc_public_60a83d2296b51ee6a53153e9ba96ba9020391b0c8952895d9d60a0a629ac6bb6
    "deb:python3-imageio=2.4.1-5:./usr/lib/python3/dist-packages/imageio/resources/images/stent.npz")

get_filename_component(_hash "${ExternalData_CUSTOM_LOCATION}" NAME)
get_filename_component(_store "${ExternalData_CUSTOM_FILE}" DIRECTORY)
get_filename_component(_store "${_store}" DIRECTORY)
set(_offline "${_store}/.public-unreachable")
if(NOT DEFINED _vrc_public_${_hash})
  set(ExternalData_CUSTOM_ERROR "no public source known for this hash")
elseif(EXISTS "${_offline}")
  file(READ "${_offline}" _why)
  set(ExternalData_CUSTOM_ERROR "${_why}")
elseif("${_vrc_public_${_hash}}" MATCHES "^deb:([^:]+):(.+)$")
  set(_pkg "${CMAKE_MATCH_1}")
  set(_member "${CMAKE_MATCH_2}")
  set(_dir "${ExternalData_CUSTOM_FILE}-deb")
  file(REMOVE_RECURSE "${_dir}")
  file(MAKE_DIRECTORY "${_dir}")
  execute_process(COMMAND apt-get download -q "${_pkg}" WORKING_DIRECTORY "${_dir}"
                  RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_VARIABLE _err
                  TIMEOUT ${ExternalData_TIMEOUT_ABSOLUTE})
  file(GLOB _debs "${_dir}/*.deb")
  if(NOT _rc EQUAL 0 OR NOT _debs)
    string(REGEX MATCH "E: [^\n]*" _why "${_err}")
    if(NOT _why)
      set(_why "exit ${_rc}")
    endif()
    set(ExternalData_CUSTOM_ERROR "apt-get download ${_pkg}: ${_why}")
  else()
    list(GET _debs 0 _deb)
    execute_process(COMMAND dpkg-deb --fsys-tarfile "${_deb}"
                    COMMAND tar -xOf - "${_member}"
                    OUTPUT_FILE "${ExternalData_CUSTOM_FILE}" RESULTS_VARIABLE _rcs
                    ERROR_VARIABLE _err)
    if(NOT _rcs STREQUAL "0;0")
      string(STRIP "${_err}" _err)
      set(ExternalData_CUSTOM_ERROR "${_pkg}: ${_member}: not unpacked (${_err})")
    endif()
  endif()
  file(REMOVE_RECURSE "${_dir}")
else()
  set(_url "${_vrc_public_${_hash}}")
  file(DOWNLOAD "${_url}" "${ExternalData_CUSTOM_FILE}" STATUS _status
       INACTIVITY_TIMEOUT ${ExternalData_TIMEOUT_INACTIVITY}
       TIMEOUT ${ExternalData_TIMEOUT_ABSOLUTE})
  list(GET _status 0 _err)
  list(GET _status 1 _msg)
  if(_err)
    set(ExternalData_CUSTOM_ERROR "${_url}: ${_msg}")
    # A host or a network that is not there: the same for every file.
    if(_err EQUAL 6 OR _err EQUAL 7 OR _err EQUAL 28 OR _err EQUAL 5)
      file(WRITE "${_offline}" "${_msg}")
    endif()
  endif()
endif()
