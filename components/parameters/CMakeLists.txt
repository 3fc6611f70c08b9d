# cdik_parameters: ROS 2 parameters on a plain Fast DDS participant (the six parameter services for clients of
# both ROS 2 RMWs, /parameter_events, a vendor-neutral parameter topic; the ROS plumbing is cdik_ros_dds's)
# and its client. Generic: it knows parameter declarations, not the controller.
add_library(cdik_parameters SHARED
  src/markdown_table.cpp
  src/numeric_view.cpp
  src/parameter_client.cpp
  src/parameter_declaration.cpp
  src/parameter_messages.cpp
  src/parameter_queries.cpp
  src/parameter_server.cpp
  src/parameter_store.cpp
  src/parameter_value.cpp
  src/ros_names.cpp
  src/value_text.cpp
  src/wire_conversion.cpp)
add_library(cdik::parameters ALIAS cdik_parameters)
set_target_properties(cdik_parameters PROPERTIES EXPORT_NAME parameters OUTPUT_NAME cdik_parameters)
cdik_strict_warnings(cdik_parameters)
target_include_directories(cdik_parameters PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(cdik_parameters PUBLIC cdik_ros_dds cdik_msgs fastrtps PRIVATE spdlog::spdlog Threads::Threads)

# cdik's controller tunables as parameter declarations, and their all-or-nothing apply to a ControllerConfig.
add_library(cdik_controller_parameters SHARED src/controller_parameters.cpp)
add_library(cdik::controller_parameters ALIAS cdik_controller_parameters)
set_target_properties(cdik_controller_parameters PROPERTIES
  EXPORT_NAME controller_parameters OUTPUT_NAME cdik_controller_parameters)
cdik_strict_warnings(cdik_controller_parameters)
target_link_libraries(cdik_controller_parameters PUBLIC cdik_parameters cdik_core)

add_executable(cdik-param apps/cdik_param.cpp apps/param_commands.cpp)
cdik_strict_warnings(cdik-param)
target_link_libraries(cdik-param PRIVATE cdik_controller_parameters CLI11::CLI11)

add_executable(cdik-param-table apps/cdik_param_table.cpp)
cdik_strict_warnings(cdik-param-table)
target_link_libraries(cdik-param-table PRIVATE cdik_controller_parameters CLI11::CLI11)

install(TARGETS cdik_parameters cdik_controller_parameters
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS cdik-param cdik-param-table RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(CDIK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
