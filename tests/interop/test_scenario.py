"""End-to-end on one host: cdik_node and the Python ROS 2-style nodes (Cyclone DDS) as separate processes.

test_same_host: the operator circles the box, the box being an OctoMap from the Python obstacle node (the node's
scene has no box primitive); the clearance goes 10 -> 20 mm through the parameter topic at 4 s and 20 -> 15 mm
through the service topics at 8 s; the Python listeners check commands, distances and parameter events
(scenario.check_scenario).
test_real_octomap_geb079: the same with a real map (../shared/data/octomap/geb079.bt, a scanned corridor at 8 cm,
placed as the obstacle tests place it) instead of the box: the node takes it from Python and keeps the clearance
from its voxels.
"""
import json
import os

import pytest

from scenario import Host, SHARED_DIR, check_scenario, run_scenario

DOMAIN_BASE = 190 + (os.getpid() % 6) * 3  # 190..207; the netns cases use 220..229


def test_same_host(tmp_path):
    result = run_scenario(tmp_path, DOMAIN_BASE, Host(), Host())
    report = {}
    try:
        check_scenario(result, report)
    finally:
        print("measured:", json.dumps(report, indent=1))


def test_real_octomap_geb079(tmp_path):
    geb079 = SHARED_DIR / "data" / "octomap" / "geb079.bt"
    if not geb079.exists():
        pytest.skip(f"the real OctoMap {geb079} is absent (set CDIK_SHARED_DIR)")
    result = run_scenario(tmp_path, DOMAIN_BASE + 1, Host(), Host(), map_file=geb079, map_frame="geb079",
                          play_s=6.0, changes=[])
    report = {"map bytes": result["obstacle"]["bytes"], "map resolution": result["obstacle"]["resolution"]}
    try:
        assert result["obstacle"]["id"] == "OcTree" and result["obstacle"]["resolution"] == pytest.approx(0.08)
        check_scenario(result, report, box_scenario=False)
    finally:
        print("measured:", json.dumps(report, indent=1))
