"""Known defects of the equipment cdik runs on, kept out of the default run with the reason said, and runnable on
demand (CDIK_ROS2_KNOWN_DEFECTS=1) so that each shows again, and shows when it is fixed.

None at present. The one this file held: Debian 12's Fast DDS 2.9.1 aborted in its statistics code
(OutputTrafficManager.hpp:87, `it != collection_.end()`) as soon as two ROS 2 Jazzy rmw_cyclonedds_cpp participants
were on the domain (eProsima/Fast-DDS#5704, fixed upstream in 2.10 and later). cdik's UDP transport now selects
each remote reader's unicast locators, so Fast DDS opens them before it sends there
(cdik/ros_dds/src/unicast_udp_transport.hpp); the Jazzy Cyclone cases of test_cdik_cli.py (one host and
test_jazzy_cyclonedds_on_another_host) and the scenario (both) run.
"""
import os

import pytest

_KNOWN_DEFECTS = {}  # test function name -> (predicate on the call's parameters, reason)


def pytest_collection_modifyitems(config, items):
    if os.environ.get("CDIK_ROS2_KNOWN_DEFECTS") == "1":
        return
    for item in items:
        known = _KNOWN_DEFECTS.get(item.originalname)
        callspec = getattr(item, "callspec", None)
        if known and callspec is not None and known[0](callspec.params):
            item.add_marker(pytest.mark.skip(reason=known[1]))
