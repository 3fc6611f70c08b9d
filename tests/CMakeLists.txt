# Whole-project tests (those of a single component live in components/<name>/tests).

# An out-of-tree project can find_package(cdik) from an install and link cdik::msgs.
add_test(NAME find_package_cdik
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/run_find_package_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(find_package_cdik PROPERTIES LABELS package)

# Fuzz targets of what cdik decodes from outside (issue 15, point 3): built with -DCDIK_FUZZ=ON.
if(CDIK_BUILD_NODE)
  add_subdirectory(fuzz)
endif()

# Interoperability with ROS 2-style Python nodes on Cyclone DDS, across hosts, and the wire check (issue 7).
if(CDIK_BUILD_NODE)
  add_subdirectory(interop)
endif()

# Against real ROS 2 (the Humble and Jazzy builds in ../shared/ros2-*/, skipped when absent): rclpy nodes and the
# ros2 command line on both RMWs, the cdik_msgs ROS 2 package (issue 11).
add_subdirectory(ros2)

# The DDS Security keystore tool deploy/security/cdik-keystore.sh (issue 14).
add_subdirectory(security)

# Deployment (issue 15, point 5): the Debian package, the systemd units, the node's notify protocol. Faults and bad
# input (issue 15): the bad-input corpus.
if(CDIK_BUILD_NODE)
  add_subdirectory(deploy)
  add_subdirectory(faults)
endif()
