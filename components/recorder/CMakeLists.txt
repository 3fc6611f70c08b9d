# cdik recordings (issue 13, point 3): cdik-record writes ROS 2 topics from DDS into MCAP files the way rosbag2
# does, cdik-replay plays them back into DDS, cdik-track-to-mcap turns cdik-track's offline runs into the same
# layout. Python on the project's venv (cyclonedds, mcap; deploy/requirements.txt): there is no MCAP C++ library in
# Debian 12, and the recorder needs no C++ of its own. Types and schemas come from idl/ at run time.

set(CDIK_RECORDER_PYTHON_DIR "${CMAKE_CURRENT_SOURCE_DIR}/python")
set(cdik_recorder_tools "record|cdik-record" "replay|cdik-replay" "track_to_mcap|cdik-track-to-mcap")
foreach(entry IN LISTS cdik_recorder_tools)
  string(REPLACE "|" ";" fields "${entry}")
  list(GET fields 0 CDIK_TOOL_MODULE)
  list(GET fields 1 CDIK_TOOL_NAME)
  # Build tree: bin/ of this folder; the wrapper finds the package in the source tree (or beside an install).
  configure_file(scripts/cdik-python-tool.in "${CMAKE_CURRENT_BINARY_DIR}/bin/${CDIK_TOOL_NAME}" @ONLY
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  install(PROGRAMS "${CMAKE_CURRENT_BINARY_DIR}/bin/${CDIK_TOOL_NAME}" DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
install(DIRECTORY python/cdik_recorder DESTINATION ${CMAKE_INSTALL_DATADIR}/cdik/python
  PATTERN "__pycache__" EXCLUDE)
# The Humble layouts of types that kept their DDS name across distros (components/ros_dds/idl: Marker, the graph
# types), for `--ros-distro humble`; the top CMakeLists installs idl/ itself into share/cdik/idl.
install(DIRECTORY "${PROJECT_SOURCE_DIR}/components/ros_dds/idl/" DESTINATION ${CMAKE_INSTALL_DATADIR}/cdik/idl_humble)

if(CDIK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
