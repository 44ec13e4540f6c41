# The rig as it is built, run and installed, in one place.
#
# MWD_RIG_EXECUTABLES are the executables deploy/rig.sh (and so deploy/demo.sh) runs. The target
# `mwd-rig` builds exactly them, and build/rig-executables.txt lists them for rig.sh, which
# refuses to start an executable the list lacks: a service added to the rig but not to this list
# fails at once, on every machine, instead of on a fresh clone only.
#
# MWD_INSTALLED_EXECUTABLES are what `cmake --install` and the Debian package (cpack -G DEB)
# put in /usr/bin: the rig's executables and the surface tools.
# Rig software installs into /usr (configs in /etc), as a Debian package does; stage an install
# with DESTDIR=DIR cmake --install build.
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix" FORCE)
endif()
include(GNUInstallDirs)

set(MWD_RIG_EXECUTABLES
    mwd-monitor
    mwd-gateway
    mwd-solver
    mwd-rig-depth
    mwd-acquisition
    mwd-log
    mwd-survey
    mwd-dashboard)

set(MWD_INSTALLED_EXECUTABLES
    ${MWD_RIG_EXECUTABLES}
    mwd-can-bridge
    mwd-record
    mwd-replay
    mwd-calibrate
    mwd-mcap
    mwd-solve
    mwd-turntable
    mwd-field)

# The services that run under systemd, one unit each in deploy/systemd/, and the target that
# starts the rig.
set(MWD_SYSTEMD_UNITS
    mwd-acquisition.service
    mwd-solver.service
    mwd-solver-standby.service
    mwd-gateway.service
    mwd-rig-depth.service
    mwd-can-bridge.service
    mwd-record.service
    mwd-dashboard.service
    mwd-rig.target)

# The default configs, installed as /etc/mwd/<name> (dpkg conffiles: an upgrade keeps edits).
set(MWD_CONFIG_FILES
    acquisition.yaml
    solver.yaml
    solver-standby.yaml
    gateway.yaml
    can_bridge.yaml
    dashboard.yaml)

foreach(_exe IN LISTS MWD_INSTALLED_EXECUTABLES)
  if(NOT TARGET ${_exe})
    message(FATAL_ERROR "cmake/MwdRig.cmake lists ${_exe}, but no target of that name exists")
  endif()
endforeach()

add_custom_target(mwd-rig DEPENDS ${MWD_RIG_EXECUTABLES})
set(MWD_RIG_EXECUTABLES_FILE ${PROJECT_BINARY_DIR}/rig-executables.txt)
list(JOIN MWD_RIG_EXECUTABLES "\n" _mwd_rig_lines)
file(GENERATE OUTPUT ${MWD_RIG_EXECUTABLES_FILE} CONTENT "${_mwd_rig_lines}\n")

# ---------------------------------------------------------------------------------------------
# Installation. The prefix is /usr for the package; the configs go to /etc/mwd as Debian wants.
# Every installed file is also written to build/package/manifest.txt, the list the package test
# compares the .deb with.
set(MWD_PACKAGE_MANIFEST ${PROJECT_BINARY_DIR}/package/manifest.txt)
set(_mwd_manifest)

# mwd_install_files(DESTINATION <dir relative to the prefix, or absolute> FILES <paths...>)
function(mwd_install_files)
  cmake_parse_arguments(ARG "" "DESTINATION" "FILES" ${ARGN})
  install(FILES ${ARG_FILES} DESTINATION ${ARG_DESTINATION})
  if(IS_ABSOLUTE "${ARG_DESTINATION}")
    set(_dir ${ARG_DESTINATION})
  else()
    set(_dir ${CMAKE_INSTALL_PREFIX}/${ARG_DESTINATION})
  endif()
  foreach(_file IN LISTS ARG_FILES)
    get_filename_component(_name ${_file} NAME)
    list(APPEND _mwd_manifest ${_dir}/${_name})
  endforeach()
  set(_mwd_manifest ${_mwd_manifest} PARENT_SCOPE)
endfunction()

if(NOT CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  message(WARNING "CMAKE_INSTALL_PREFIX is ${CMAKE_INSTALL_PREFIX}: the Debian package (cpack) "
                  "needs /usr (configure a new build directory, or pass -DCMAKE_INSTALL_PREFIX=/usr)")
endif()
set(MWD_DATA_DIR ${CMAKE_INSTALL_DATADIR}/mwd)
set(MWD_CONFIG_DIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/mwd)

install(TARGETS ${MWD_INSTALLED_EXECUTABLES} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(_exe IN LISTS MWD_INSTALLED_EXECUTABLES)
  list(APPEND _mwd_manifest ${CMAKE_INSTALL_FULL_BINDIR}/${_exe})
endforeach()
# The PKI script (docs/SECURITY.md), with the package's version in its --version.
set(MWD_VERSION ${PROJECT_VERSION})
configure_file(${PROJECT_SOURCE_DIR}/deploy/security/mwd-pki ${PROJECT_BINARY_DIR}/package/mwd-pki
               @ONLY)
install(PROGRAMS ${PROJECT_BINARY_DIR}/package/mwd-pki DESTINATION ${CMAKE_INSTALL_BINDIR})
list(APPEND _mwd_manifest ${CMAKE_INSTALL_FULL_BINDIR}/mwd-pki)
list(TRANSFORM MWD_CONFIG_FILES PREPEND ${PROJECT_SOURCE_DIR}/deploy/config/
     OUTPUT_VARIABLE _mwd_paths)
mwd_install_files(DESTINATION ${MWD_CONFIG_DIR} FILES ${_mwd_paths})
# The options every unit adds to its command line (the security switch), a conffile too.
install(FILES ${PROJECT_SOURCE_DIR}/deploy/config/mwd.default
        DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/default RENAME mwd)
list(APPEND _mwd_manifest ${CMAKE_INSTALL_FULL_SYSCONFDIR}/default/mwd)
mwd_install_files(DESTINATION ${MWD_DATA_DIR}/fastdds
                  FILES ${PROJECT_SOURCE_DIR}/deploy/fastdds/mwd_single_host.xml
                        ${PROJECT_SOURCE_DIR}/deploy/fastdds/mwd_test_loopback.xml
                        ${PROJECT_SOURCE_DIR}/deploy/fastdds/mwd_discovery_server.xml
                        ${PROJECT_SOURCE_DIR}/deploy/fastdds/mwd_server.xml
                        ${PROJECT_SOURCE_DIR}/deploy/fastdds/mwd_unicast_peers.xml)
mwd_install_files(DESTINATION ${MWD_DATA_DIR}/can FILES ${PROJECT_SOURCE_DIR}/deploy/can/mwd.dbc)
mwd_install_files(DESTINATION ${MWD_DATA_DIR}/scenarios
                  FILES ${PROJECT_SOURCE_DIR}/deploy/scenarios/demo.yaml
                        ${PROJECT_SOURCE_DIR}/deploy/scenarios/three_tools.yaml)
list(TRANSFORM MWD_SYSTEMD_UNITS PREPEND ${PROJECT_SOURCE_DIR}/deploy/systemd/
     OUTPUT_VARIABLE _mwd_paths)
mwd_install_files(DESTINATION lib/systemd/system FILES ${_mwd_paths})
mwd_install_files(DESTINATION ${CMAKE_INSTALL_DOCDIR}
                  FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/DEPLOY.md
                        ${PROJECT_SOURCE_DIR}/docs/RIG.md ${PROJECT_SOURCE_DIR}/docs/SECURITY.md)

list(JOIN _mwd_manifest "\n" _mwd_manifest_lines)
file(GENERATE OUTPUT ${MWD_PACKAGE_MANIFEST} CONTENT "${_mwd_manifest_lines}\n")

# ---------------------------------------------------------------------------------------------
# The Debian package: cpack -G DEB (in build/) makes mwd_<version>_amd64.deb.
set(_mwd_conffiles ${PROJECT_BINARY_DIR}/package/conffiles)
list(TRANSFORM MWD_CONFIG_FILES PREPEND ${MWD_CONFIG_DIR}/ OUTPUT_VARIABLE _mwd_conffile_lines)
list(APPEND _mwd_conffile_lines ${CMAKE_INSTALL_FULL_SYSCONFDIR}/default/mwd)
list(JOIN _mwd_conffile_lines "\n" _mwd_conffile_lines)
file(GENERATE OUTPUT ${_mwd_conffiles} CONTENT "${_mwd_conffile_lines}\n")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME mwd)
set(CPACK_PACKAGE_VENDOR "Open MWD middleware")
set(CPACK_PACKAGE_CONTACT "Open MWD middleware maintainers <mwd@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_DESCRIPTION
    "Measurement-while-drilling rig software: acquisition, attitude solver, legacy serial\n\
gateway with SQLite log store, CAN bridge, rig depth, recorder, and the surface tools.\n\
The services run under systemd (mwd-rig.target).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# adduser: the postinst creates the mwd system user. openssl: mwd-pki makes the rig's PKI with it
# (a rig without DDS Security does not need it, hence Recommends).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "openssl")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${_mwd_conffiles}
    ${PROJECT_SOURCE_DIR}/deploy/package/postinst
    ${PROJECT_SOURCE_DIR}/deploy/package/prerm
    ${PROJECT_SOURCE_DIR}/deploy/package/postrm)
include(CPack)

# ---------------------------------------------------------------------------------------------
# Tests of the above: the package (cpack, its file list, control files and systemd units), and
# deploy/rig.sh against the list (it must refuse an executable the list lacks).
if(MWD_BUILD_TESTS)
  add_test(NAME package_deb
           COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/package/check-package.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(package_deb PROPERTIES LABELS package TIMEOUT 900)

  add_test(NAME rig_sh_runs_only_listed_and_built_executables
           COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/rig.sh --check
                   --bin-dir ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
  set_tests_properties(rig_sh_runs_only_listed_and_built_executables PROPERTIES LABELS unit)

  set(_mwd_partial_list ${MWD_RIG_EXECUTABLES})
  list(REMOVE_ITEM _mwd_partial_list mwd-rig-depth)
  list(JOIN _mwd_partial_list "\n" _mwd_partial_list)
  set(_mwd_partial_file ${PROJECT_BINARY_DIR}/package/rig-executables-without-depth.txt)
  file(GENERATE OUTPUT ${_mwd_partial_file} CONTENT "${_mwd_partial_list}\n")
  add_test(NAME rig_sh_refuses_an_executable_missing_from_the_list
           COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/rig.sh --check
                   --bin-dir ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --executables ${_mwd_partial_file})
  set_tests_properties(rig_sh_refuses_an_executable_missing_from_the_list PROPERTIES
    LABELS unit PASS_REGULAR_EXPRESSION "mwd-rig-depth is not in the rig.s executables")
endif()
