# cdik_parameters tests. Unit tests run in one process; the multi-process tests start the test server
# (param_test_server.cpp) and clients as real separate processes, each test on its own DDS domain
# (support/test_domains.hpp), and wait for matching rather than sleeping.

add_library(cdik_parameters_test_support STATIC support/child_process.cpp)
cdik_strict_warnings(cdik_parameters_test_support)
target_include_directories(cdik_parameters_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(cdik_param_test_server param_test_server.cpp)
cdik_strict_warnings(cdik_param_test_server)
target_link_libraries(cdik_param_test_server PRIVATE cdik_controller_parameters CLI11::CLI11)
target_compile_definitions(cdik_param_test_server PRIVATE CDIK_QOS_FILE="${PROJECT_SOURCE_DIR}/qos/cdik_qos.xml")

add_executable(cdik_param_test_client param_test_client.cpp)
cdik_strict_warnings(cdik_param_test_client)
target_link_libraries(cdik_param_test_client PRIVATE cdik_parameters CLI11::CLI11)

cdik_add_gtest(cdik_parameters_tests
  SOURCES test_parameter_store.cpp test_value_text.cpp test_controller_parameters.cpp test_readme_table.cpp
  LIBS cdik_controller_parameters cdik_parameters_test_support
  LABELS parameters)
target_compile_definitions(cdik_parameters_tests PRIVATE
  CDIK_PARAM_TABLE_EXE="$<TARGET_FILE:cdik-param-table>"
  CDIK_PARAMETERS_README="${PROJECT_SOURCE_DIR}/README.md")
add_dependencies(cdik_parameters_tests cdik-param-table)

cdik_add_gtest(cdik_parameters_process_tests
  SOURCES test_cli.cpp test_services.cpp test_topics.cpp
  LIBS cdik_controller_parameters cdik_parameters_test_support yaml-cpp
  LABELS parameters)
target_compile_definitions(cdik_parameters_process_tests PRIVATE
  CDIK_PARAM_EXE="$<TARGET_FILE:cdik-param>"
  CDIK_PARAM_TEST_SERVER_EXE="$<TARGET_FILE:cdik_param_test_server>"
  CDIK_PARAM_TEST_CLIENT_EXE="$<TARGET_FILE:cdik_param_test_client>")
add_dependencies(cdik_parameters_process_tests cdik-param cdik_param_test_server cdik_param_test_client)

# A Cyclone DDS Python peer (another vendor) against the test server: parameter events, the parameter topic,
# and the service topics as an rmw_cyclonedds client puts them on the wire (the request header in the payload).
if(EXISTS "${CDIK_VENV}/bin/python")
  add_test(NAME cdik_parameters_cyclone_peer
    COMMAND "${CDIK_VENV}/bin/python" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/test_cyclone_peer.py")
  set_tests_properties(cdik_parameters_cyclone_peer PROPERTIES
    LABELS "parameters;interop"
    TIMEOUT 180
    ENVIRONMENT "CDIK_PARAM_TEST_SERVER=$<TARGET_FILE:cdik_param_test_server>;CDIK_PARAM_TEST_DOMAIN=189")
else()
  message(STATUS "cdik_parameters: no Python venv at ${CDIK_VENV}; the Cyclone DDS peer test is not registered")
endif()
