"""Known defects of the equipment cdik runs on, kept out of the default run with the reason said, and runnable on
demand (CDIK_ROS2_KNOWN_DEFECTS=1) so that each shows again, and shows when it is fixed.

- Debian 12's Fast DDS 2.9.1 (what cdik_node links) aborts in its statistics code (OutputTrafficManager.hpp:87,
  `it != collection_.end()`, from a UDP send of the EDP writer) as soon as two ROS 2 Jazzy rmw_cyclonedds_cpp
  participants are on the domain: Jazzy's Cyclone RMW uses `ParticipantIndex auto`, and Fast DDS 2.9.1 then sends to
  a locator it never opened an output channel for. Upstream eProsima/Fast-DDS#5704 fixes it (backported to 2.14,
  2.10 and 2.6, not to 2.9). A Humble rmw_fastrtps_cpp node (the same Fast DDS 2.9.1) aborts the same way; cdik's
  transports and profiles make no difference. Every case below runs a ROS 2 CLI or several rclpy nodes on Jazzy's
  Cyclone RMW beside cdik_node, so it dies there. Workaround on the ROS 2 side: CYCLONEDDS_URI with
  <Discovery><ParticipantIndex>none</ParticipantIndex></Discovery> for the Jazzy peers.
"""
import os

import pytest

_TWO_JAZZY_CYCLONE_PARTICIPANTS = {"test_ros2_cli_against_the_node", "test_ros_defaults_drive_the_node",
                                   "test_scenario"}
_REASON = ("KNOWN DEFECT (Fast DDS 2.9.1, eProsima/Fast-DDS#5704): cdik_node aborts beside two Jazzy "
           "rmw_cyclonedds_cpp participants; tests/ros2/conftest.py says more. Run with CDIK_ROS2_KNOWN_DEFECTS=1")


def pytest_collection_modifyitems(config, items):
    if os.environ.get("CDIK_ROS2_KNOWN_DEFECTS") == "1":
        return
    for item in items:
        callspec = getattr(item, "callspec", None)
        if item.originalname in _TWO_JAZZY_CYCLONE_PARTICIPANTS and callspec is not None and \
                callspec.params.get("distro") == "jazzy" and callspec.params.get("rmw") == "rmw_cyclonedds_cpp":
            item.add_marker(pytest.mark.skip(reason=_REASON))
