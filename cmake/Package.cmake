# What `cmake --install` puts where, beyond the programs, and the Debian package CPack makes of it
# (tools/package.sh: configured with CMAKE_INSTALL_PREFIX=/usr; a source install keeps /usr/local).
#   units    PREFIX/lib/systemd/system (/lib/systemd/system for /usr), generated from deploy/systemd/*.in
#   configs  SYSCONFDIR/lcm-arm (/etc/lcm-arm for /usr): conffiles in the package
#   docs     PREFIX/share/doc/lcm-arm, with deploy/*.toml and config/programs/ as examples/
#   types    PREFIX/share/java/lcm-arm-types.jar (cmake/LcmTypes.cmake) and PREFIX/lib/python3/dist-packages/arm
include(GNUInstallDirs)

# For /usr, Debian's places: /lib/systemd/system (lintian wants the units there) and /etc/lcm-arm. Elsewhere, paths
# under the prefix (systemd searches /usr/local/lib/systemd/system).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(default_unit_dir /lib/systemd/system)
  set(ARM_CONFIG_DIR /etc/lcm-arm)
else()
  set(default_unit_dir lib/systemd/system)
  set(ARM_CONFIG_DIR ${CMAKE_INSTALL_SYSCONFDIR}/lcm-arm)
endif()
set(ARM_SYSTEMD_UNIT_DIR ${default_unit_dir} CACHE PATH "Where the systemd unit templates are installed")

# One source per unit: its template, with the install's bindir and the shared sandbox written in.
set(ARM_UNIT_BINDIR ${CMAKE_INSTALL_FULL_BINDIR})
file(READ ${PROJECT_SOURCE_DIR}/deploy/systemd/sandbox.conf.in ARM_UNIT_SANDBOX)
string(STRIP "${ARM_UNIT_SANDBOX}" ARM_UNIT_SANDBOX)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/deploy/systemd/sandbox.conf.in)
set(ARM_UNITS_DIR ${PROJECT_BINARY_DIR}/deploy/systemd CACHE INTERNAL "the generated systemd units")
foreach(process plant controller bridge)
  configure_file(${PROJECT_SOURCE_DIR}/deploy/systemd/arm-${process}@.service.in
                 ${ARM_UNITS_DIR}/arm-${process}@.service @ONLY)
  install(FILES ${ARM_UNITS_DIR}/arm-${process}@.service DESTINATION ${ARM_SYSTEMD_UNIT_DIR})
endforeach()

file(GLOB config_files ${PROJECT_SOURCE_DIR}/config/*.toml)
install(FILES ${config_files} DESTINATION ${ARM_CONFIG_DIR})

set(ARM_DOC_DIR ${CMAKE_INSTALL_DATADIR}/doc/lcm-arm)
file(GLOB doc_files ${PROJECT_SOURCE_DIR}/docs/*.md ${PROJECT_SOURCE_DIR}/docs/*.png)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${doc_files} DESTINATION ${ARM_DOC_DIR})
file(GLOB example_files ${PROJECT_SOURCE_DIR}/deploy/*.toml)
install(FILES ${example_files} DESTINATION ${ARM_DOC_DIR}/examples)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/programs DESTINATION ${ARM_DOC_DIR}/examples)
install(DIRECTORY ${ARM_LCMTYPES_PYTHON_DIR}/arm DESTINATION lib/python3/dist-packages
  PATTERN __pycache__ EXCLUDE PATTERN "*.pyc" EXCLUDE)

set(ARM_PACKAGE_VERSION ${PROJECT_VERSION} CACHE STRING "The Debian package's version")

# Manual pages made from each program's --help (help2man), for the package: tools/package.sh turns them on.
option(ARM_MAN_PAGES "Make and install man pages from the programs' --help (needs help2man)" OFF)
if(ARM_MAN_PAGES)
  find_program(HELP2MAN_EXECUTABLE help2man REQUIRED)
  set(man_pages "")
  set(what_arm-plant "the simulated arm, or its drives emulated on CAN")
  set(what_arm-controller "trajectory, inverse kinematics and joint control of the arm")
  set(what_arm-bridge "the bridge between LCM and the arm's CAN motor drivers")
  set(what_armctl "the arm operator's command-line tool")
  set(what_arm-view "a live view of the arm in a browser")
  set(what_arm-sim "the arm's nodes on a simulated clock, faster than real time")
  set(what_arm-lcm-spy "lcm-spy with the arm's message types")
  foreach(program arm-plant arm-controller arm-bridge armctl arm-view arm-sim arm-lcm-spy)
    if(program STREQUAL "arm-lcm-spy")  # a copy under its installed name, which the page then shows
      set(executable ${PROJECT_BINARY_DIR}/man/arm-lcm-spy)
      configure_file(${PROJECT_SOURCE_DIR}/tools/lcm-spy.sh ${executable} COPYONLY)
      set(depends ${PROJECT_SOURCE_DIR}/tools/lcm-spy.sh)
    else()
      set(executable $<TARGET_FILE:${program}>)
      set(depends ${program})
    endif()
    set(page ${PROJECT_BINARY_DIR}/man/${program}.1)
    add_custom_command(OUTPUT ${page}.gz
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/man
      COMMAND ${HELP2MAN_EXECUTABLE} --no-info --no-discard-stderr --name "${what_${program}}"
              --version-string ${ARM_PACKAGE_VERSION} --output ${page} ${executable}
      COMMAND gzip -9nf ${page}
      DEPENDS ${depends} VERBATIM)
    list(APPEND man_pages ${page}.gz)
  endforeach()
  add_custom_target(arm_man_pages ALL DEPENDS ${man_pages})
  install(FILES ${man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

# The Debian package: tools/package.sh gives ARM_PACKAGE_VERSION (the project's version and the commit).
set(ARM_PACKAGE_MAINTAINER "lcm-arm maintainers <maintainers@users.noreply.lcmarm.example>")
set(package_extra ${PROJECT_BINARY_DIR}/deb)
# conffiles: every file under /etc/lcm-arm, so that dpkg keeps an operator's edits on upgrade.
set(conffiles "")
foreach(file IN LISTS config_files)
  get_filename_component(name ${file} NAME)
  string(APPEND conffiles "${ARM_CONFIG_DIR}/${name}\n")
endforeach()
file(CONFIGURE OUTPUT ${package_extra}/conffiles CONTENT "${conffiles}")
foreach(script postinst prerm postrm)
  configure_file(${PROJECT_SOURCE_DIR}/deploy/debian/${script} ${package_extra}/${script} COPYONLY)
endforeach()
# Debian's copyright file and its changelog (a native package's changelog.gz), both in the doc directory.
# The date is the day's (the commit's under tools/package.sh, which sets SOURCE_DATE_EPOCH), so that a configure
# rewrites the file, and a build remakes changelog.gz, only when the version or the day changes.
string(TIMESTAMP build_date "%a, %d %b %Y 00:00:00 +0000" UTC)
file(CONFIGURE OUTPUT ${package_extra}/changelog CONTENT
  "lcm-arm (${ARM_PACKAGE_VERSION}) unstable; urgency=medium\n\n  * Built by tools/package.sh from lcm-arm ${ARM_PACKAGE_VERSION}.\n\n -- ${ARM_PACKAGE_MAINTAINER}  ${build_date}\n")
add_custom_command(OUTPUT ${package_extra}/changelog.gz
  COMMAND gzip -9nf -k ${package_extra}/changelog
  DEPENDS ${package_extra}/changelog VERBATIM)
add_custom_target(arm_package_changelog ALL DEPENDS ${package_extra}/changelog.gz)
install(FILES ${package_extra}/changelog.gz DESTINATION ${ARM_DOC_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/deploy/debian/copyright DESTINATION ${ARM_DOC_DIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME lcm-arm)
set(CPACK_PACKAGE_VERSION ${ARM_PACKAGE_VERSION})
set(CPACK_PACKAGE_CONTACT ${ARM_PACKAGE_MAINTAINER})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "real-time control of a 3-joint planar arm over LCM and SocketCAN")
# The long description, its lines as they are: CPack puts the summary above it and indents every line.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "lcm-arm runs a robot arm from processes that exchange typed LCM messages at
a fixed rate: arm-plant simulates the arm, arm-controller plans and controls
it, and arm-bridge drives the real arm's motor drivers over SocketCAN. armctl
is the operator's tool and arm-view shows the arm in a browser.

The package holds the programs, systemd unit templates for each arm
(arm-plant@NAME, arm-controller@NAME, arm-bridge@NAME), the configs in
/etc/lcm-arm, and the LCM types for Java (lcm-spy) and Python.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # lcm-arm_VERSION_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # Depends: from what the programs link (dpkg-shlibdeps)
# lcm-spy (arm-lcm-spy) needs Java, LCM's jar and jchart2d; armctl doctor runs ip; the Python types need python3.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "default-jre | java-runtime, liblcm-java, libjchart2d-java, python3, iproute2")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "can-utils, gnuplot-nox, liblcm-bin")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${package_extra}/conffiles ${package_extra}/postinst ${package_extra}/prerm ${package_extra}/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)  # scripts 0755, the rest 0644
set(CPACK_STRIP_FILES ON)
# Absolute destinations (/etc, /lib) land in the package's staging tree, never in this machine's root.
set(CPACK_SET_DESTDIR ON)
set(CPACK_WARN_ON_ABSOLUTE_INSTALL_DESTINATION OFF)
include(CPack)
