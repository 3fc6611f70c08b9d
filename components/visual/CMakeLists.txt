# cdik_visual: what the visual topics show, without DDS: the scene's tf frames from the URDFs (scene_frames.hpp)
# and the one URDF of the scene for /robot_description (robot_description.hpp). The node publishes them.
add_library(cdik_visual STATIC src/scene_frames.cpp src/robot_description.cpp)
set_target_properties(cdik_visual PROPERTIES POSITION_INDEPENDENT_CODE ON)
cdik_strict_warnings(cdik_visual)
target_include_directories(cdik_visual PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(cdik_visual PUBLIC cdik_core PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2)

if(CDIK_BUILD_TESTS)
  cdik_add_gtest(cdik_visual_tests SOURCES tests/test_scene_frames.cpp tests/test_robot_description.cpp
    LIBS cdik_visual urdfdom::urdfdom_model LABELS visual)
endif()

# The core's forward kinematics by tf frame name, for tests that check /tf against the core.
add_executable(cdik-frames apps/cdik_frames.cpp)
cdik_strict_warnings(cdik-frames)
target_link_libraries(cdik-frames PRIVATE cdik_visual CLI11::CLI11)
install(TARGETS cdik-frames RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
