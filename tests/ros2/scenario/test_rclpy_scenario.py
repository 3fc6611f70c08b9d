"""The end-to-end scenario with real rclpy nodes against cdik_node (issue 11, point 5): rclpy_scenario.py.

test_scenario[<distro>-<rmw>]: on each ROS 2 tree in ../shared and each RMW, every peer on this host (the ctest
runner's own network namespace): the operator circles the box (the box being an OctoMap from the rclpy publisher),
first with ROS 2's default QoS, then with the sensor-data QoS; the clearance goes 10 -> 20 mm by
`ros2 param set` and 20 -> 15 mm by rclpy's parameter client; checked: >= 99 % of the 125 Hz commands reach the
default-QoS subscriber, no command gap of cdik's making, each change adopted within 2 cycles and announced,
min distance >= rho0 - 1.5 mm, median within 1.5 mm of each rho0 once settled.
test_across_namespaces: the same with cdik_node in one network namespace and every ROS 2 process in another,
joined by a veth pair (tests/interop/netns.py), discovery by multicast (ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET); the
traffic must cross the link. ACROSS = Jazzy + rmw_cyclonedds_cpp, Jazzy's default RMW (its participants on another
host aborted cdik_node's Fast DDS 2.9.1 until the node's UDP transport selected unicast locators, README "Real ROS
2").

Run through ctest (tests/ros2/run_ros2_pytest.sh: one case per network + mount namespace); by hand, the cases use
distinct domains.
"""
import json
import os
import time

import pytest

import rclpy_scenario as rs
from rclpy_scenario import ros2

import netns  # tests/interop, on the path through rclpy_scenario

COMBOS = [(distro, rmw) for distro in ros2.DISTROS for rmw in ros2.RMWS]
SHORT = {"rmw_fastrtps_cpp": "fastrtps", "rmw_cyclonedds_cpp": "cyclonedds"}
DOMAIN_BASE = 120  # 120..124
ACROSS = ("jazzy", "rmw_cyclonedds_cpp")


def _run_and_check(tmp_path, distro, rmw, domain, report, measure=None, **where):
    """Runs the scenario and checks it; measure(report), when given, runs between the two."""
    build = ros2.require_ros2(distro)
    ros2.require_cdik("cdik_node")
    began = time.monotonic()
    result = rs.run_scenario(tmp_path, build, rmw, domain, **where)
    report["scenario wall time (s)"] = round(time.monotonic() - began, 1)
    if measure:
        measure(report)
    rs.check(result, report)


@pytest.mark.parametrize("distro,rmw", COMBOS, ids=[f"{d}-{SHORT[r]}" for d, r in COMBOS])
def test_scenario(distro, rmw, tmp_path):
    report = {}
    try:
        _run_and_check(tmp_path, distro, rmw, DOMAIN_BASE + COMBOS.index((distro, rmw)), report)
    finally:
        print(f"\nmeasured ({distro}, {rmw}):", json.dumps(report, indent=1))


def test_across_namespaces(tmp_path):
    reason = netns.unavailable_reason()
    if reason:
        pytest.skip(f"network namespaces unavailable: {reason}")
    report = {}
    try:
        with netns.TwoHosts(f"r{os.getpid() % 100000}", multicast=True) as hosts:
            before = hosts.link_bytes()

            def link(report):
                received, sent = (now - then for now, then in zip(hosts.link_bytes(), before))
                report["bytes over the veth (node received / sent)"] = (received, sent)
                # 125 Hz commands and 25 Hz statuses out, 125 Hz poses and the 2 Hz map in: far more than this.
                assert received > 500_000 and sent > 500_000, f"too little crossed the link: {received} / {sent} B"

            _run_and_check(tmp_path, *ACROSS, DOMAIN_BASE + len(COMBOS), report, measure=link,
                           node_host=hosts.host("node"), peer_host=hosts.host("peer"),
                           extra_env={"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"})
    finally:
        print(f"\nmeasured (across namespaces, {ACROSS[0]}, {ACROSS[1]}):", json.dumps(report, indent=1))
