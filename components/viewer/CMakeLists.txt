# cdik's live view (issue 13, point 2): cdik-view serves a 3D page (viser, three.js) of a running cdik_node from
# its ROS 2 visual topics over DDS: the robot, obstacles, OctoMap voxels, contacts, targets and a status panel.
# Python on the project's venv (viser, trimesh, cyclonedds; deploy/requirements.txt); no C++ of its own. The DDS
# types come from idl/ at run time through the recorder's cdik_recorder package (dds_types.py), installed beside.

set(CDIK_VIEWER_PYTHON_DIR "${CMAKE_CURRENT_SOURCE_DIR}/python")
set(CDIK_RECORDER_PYTHON_DIR "${PROJECT_SOURCE_DIR}/components/recorder/python")
# Build tree: bin/ of this folder; the wrapper finds the packages in the source tree (or beside an install).
configure_file(scripts/cdik-view.in "${CMAKE_CURRENT_BINARY_DIR}/bin/cdik-view" @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
install(PROGRAMS "${CMAKE_CURRENT_BINARY_DIR}/bin/cdik-view" DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY python/cdik_viewer DESTINATION ${CMAKE_INSTALL_DATADIR}/cdik/python
  PATTERN "__pycache__" EXCLUDE)

if(CDIK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
