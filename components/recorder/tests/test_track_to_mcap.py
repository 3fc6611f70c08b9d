"""cdik-track's offline run as an MCAP file: the live recording's layout, read back with the independent reader.

cdik-track runs the paper's circumnavigation on ur10e_box; cdik-track-to-mcap turns its two CSVs into MCAP. The
file is read with mcap-ros2-support: the same topics, schemas and QoS metadata as a live recording, every
message decodes and re-encodes to the stored bytes, one target per trajectory row and one command per cycle
with the CSV's values, a status every 5th cycle (the node's 25 Hz), stamps = start + t.
"""
import csv
import os
import subprocess

import pytest
import yaml

import recorder_support  # noqa: F401  (sys.path)
from recorder_support import plain, read_recording, reencoded_equal, run_tool

TRACK = os.environ.get("CDIK_TRACK_EXE", "")
CIRCUMNAVIGATION = os.environ.get("CDIK_CIRCUMNAVIGATION_EXE", "")
START_S = 1_800_000_000.0
UR_JOINTS = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
             "wrist_3_joint"]


@pytest.mark.skipif(not (TRACK and CIRCUMNAVIGATION), reason="executables not given (run through ctest)")
def test_an_offline_run_converts_to_the_live_layout(tmp_path):
    trajectory, track = tmp_path / "circumnavigation.csv", tmp_path / "track.csv"
    subprocess.run([CIRCUMNAVIGATION, "--out", trajectory], check=True, capture_output=True)
    subprocess.run([TRACK, "--scene", "ur10e_box", "--trajectory", trajectory, "--out", track], check=True,
                   capture_output=True)
    out = tmp_path / "track.mcap"
    run_tool("cdik-track-to-mcap", ["--trajectory", trajectory, "--track", track, "--out", out,
                                    "--start-time", START_S])
    recording = read_recording(out)
    checked, mismatches = reencoded_equal(recording)
    assert checked == len(recording.messages) and not mismatches, mismatches[:5]
    assert recording.header.profile == "ros2"
    assert set(recording.channels) == {"/arm/target_pose", "/cdik/joint_command", "/cdik/status"}
    assert {s.name for s in recording.schemas.values()} == {"geometry_msgs/msg/PoseStamped",
                                                            "sensor_msgs/msg/JointState", "cdik_msgs/msg/Status"}
    qos = {t: yaml.safe_load(c.metadata["offered_qos_profiles"])[0] for t, c in recording.channels.items()}
    assert qos["/arm/target_pose"]["reliability"] == 2 and qos["/cdik/status"]["durability"] == 1

    trajectory_rows = list(csv.DictReader(open(trajectory, newline="")))
    track_rows = list(csv.DictReader(open(track, newline="")))
    poses, commands, statuses = (recording.on(t) for t in ("/arm/target_pose", "/cdik/joint_command", "/cdik/status"))
    assert len(poses) == len(trajectory_rows) and len(commands) == len(track_rows)
    assert len(statuses) == (len(track_rows) + 4) // 5
    for message, row in zip(poses, trajectory_rows):
        pose = plain(message.decoded)
        expected_ns = round(START_S * 1e9) + round(float(row["t"]) * 1e9)
        assert message.log_time == message.publish_time == expected_ns
        assert (pose["header"]["stamp"]["sec"] * 10**9 + pose["header"]["stamp"]["nanosec"]) == expected_ns
        assert [pose["pose"]["position"][k] for k in "xyz"] == [float(row[k]) for k in "xyz"]
    for message, row in zip(commands, track_rows):
        command = plain(message.decoded)
        assert command["name"] == UR_JOINTS
        assert command["position"] == [float(row[f"q_{j}"]) for j in UR_JOINTS]
        assert command["velocity"] == [float(row[f"qd_{j}"]) for j in UR_JOINTS]
    log_times = [m.log_time for m in recording.messages]
    assert log_times == sorted(log_times)
    status = plain(statuses[10].decoded)
    row = track_rows[50]
    assert status["state"] == 1 and status["cycle_count"] == 51
    assert status["chains"][0]["min_distance"] == float(row["min_distance"])
    assert status["chains"][0]["closest_pair"] == row["closest"]
    errors = [plain(m.decoded)["chains"][0]["position_error_m"] for m in statuses]
    # The tool tracks the box surface at the clearance: its error stays near rho0 = 10 mm.
    assert 0.005 < sorted(errors)[len(errors) // 2] < 0.015, sorted(errors)[len(errors) // 2]
    print(f"track.mcap: {out.stat().st_size} bytes, {len(poses)} targets, {len(commands)} commands, "
          f"{len(statuses)} statuses")
