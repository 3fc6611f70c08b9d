# cdik_msgs: the generated type support has the ROS 2 DDS names and XCDR1 wire layout.
cdik_add_gtest(cdik_msgs_tests
  SOURCES type_names_test.cpp round_trip_test.cpp wire_bytes_test.cpp
  LIBS cdik_msgs
  LABELS msgs)
