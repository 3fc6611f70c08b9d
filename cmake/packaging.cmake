# The Debian package: `cpack -G DEB` in the build folder writes cdik_<version>_amd64.deb (issue 15, point 5).
# Contents: every install() rule of the project (binaries, shared libraries, headers, the CMake package, QoS files,
# IDL, the embedded description) under /usr, plus the deployment files below (the example config and the discovery
# server profiles as conffiles in /etc/cdik, the systemd units, the timing log's logrotate file).
# Included from the top-level CMakeLists.txt before any target: CMAKE_INSTALL_RPATH only reaches later targets.

# Installed binaries find cdik's own libraries beside them, whatever the prefix (/usr, or a root made by
# `dpkg-deb -x`): $ORIGIN-relative RUNPATHs only, never the build folder (CMake drops the build RPATH on install).
file(RELATIVE_PATH cdik_bin_to_lib "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH "$ORIGIN/${cdik_bin_to_lib}" "$ORIGIN")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH OFF)  # Debian's libraries are on the default search path

set(cdik_deploy_dir "${CMAKE_CURRENT_LIST_DIR}/../deploy")
# Absolute destinations: /etc and /lib/systemd are not under the package's /usr prefix.
install(FILES "${cdik_deploy_dir}/cdik.yaml" "${cdik_deploy_dir}/fastdds-discovery-server.xml" DESTINATION /etc/cdik)
install(FILES "${cdik_deploy_dir}/systemd/cdik.service" "${cdik_deploy_dir}/systemd/cdik-discovery-server.service"
  DESTINATION /lib/systemd/system)
install(FILES "${cdik_deploy_dir}/logrotate/cdik" DESTINATION /etc/logrotate.d)
install(FILES "${CMAKE_CURRENT_LIST_DIR}/../README.md" DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME cdik)
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_CONTACT "cdik maintainers <cdik@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "collision-safe closed-loop IK over DDS for teleoperated robot arms")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "cdik turns an operator's sampled Cartesian poses into collision-safe joint
 commands at 125 Hz (CLIK + constrained dynamics + optimal control). A Fast DDS node speaking ROS 2's wire
 conventions, its tools, libraries, CMake package, QoS profiles, the embedded UR10e / UR5 descriptions and a
 systemd unit (cdik.service) with a Fast DDS discovery server unit.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # cdik_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# The libraries the ELF files need, as Debian package names (dpkg-shlibdeps), plus what it cannot see: useradd
# (passwd) for the service user in postinst, fast-discovery-server for cdik-discovery-server.service, the shells
# of the Python tools; their PyPI modules (viser, cyclonedds, mcap) are not in Debian: CDIK_PYTHON names a venv.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "passwd, python3")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "fastdds-tools, logrotate, systemd")
# find_package(cdik) from this package needs the headers of cdikConfig.cmake's dependencies.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "cmake, libeigen3-dev, libfastrtps-dev, libfcl-dev, libassimp-dev, liboctomap-dev,
 liburdfdom-dev, libyaml-cpp-dev, libspdlog-dev, libqhull-dev")
string(REPLACE "\n" "" CPACK_DEBIAN_PACKAGE_SUGGESTS "${CPACK_DEBIAN_PACKAGE_SUGGESTS}")
# conffiles: dpkg keeps the administrator's edits of /etc/cdik on upgrade; postinst: the service user.
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${cdik_deploy_dir}/debian/conffiles" "${cdik_deploy_dir}/debian/postinst"
  "${cdik_deploy_dir}/debian/prerm" "${cdik_deploy_dir}/debian/postrm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

include(CPack)
