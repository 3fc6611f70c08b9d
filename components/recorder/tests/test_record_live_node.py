"""A 60 s recording of the real cdik_node, read back with the independent reader (issue 13's acceptance).

cdik-record starts first (DDS domain 230), then a witness subscriber, the obstacle node (the ur10e_box box as an
OctoMap, latched), cdik_node (the interop scenario's scene without the box primitive) and the operator, which
plays the paper's circumnavigation there and back (56 s) at 125 Hz; the node's visual topics are on when it has
them (`visual:`). The recorder stops itself after 60 s. The
file is then read with mcap + mcap-ros2-support and checked per topic: the rosbag2 layout (profile, schemas,
channels and their QoS metadata), every message decoded and re-encoded to the bytes stored, counts and rates,
stamps increasing and inside the recording's span, and the values equal to what the witness received (matched
by header stamp) and, for the poses, to the operator's trajectory file.
"""
import csv
import json
import math
import signal
import subprocess
import time

import pytest
import yaml

import recorder_support as support
from recorder_support import plain, read_recording, reencoded_equal, tool_command, tool_env

import scenario  # tests/interop: the scene, the trajectory, the box map, the node's configuration

DOMAIN = 230
RECORD_S = 60.0
REQUIRED_TOPICS = ["/arm/target_pose", "/cdik/joint_command", "/cdik/status", "/octomap_binary",
                   "/parameter_events"]
VISUAL_TOPICS = ["/tf", "/tf_static", "/robot_description", "/cdik/markers"]

pytestmark = pytest.mark.skipif(not (scenario.NODE and scenario.CIRCUMNAVIGATION and scenario.BOX_OCTOMAP),
                                reason="executables not given (run through ctest)")


def there_and_back(trajectory, out):
    """The circumnavigation, then the same path backwards, as one trajectory (t continues)."""
    with open(trajectory, newline="") as handle:
        rows = list(csv.DictReader(handle))
    period = float(rows[1]["t"]) - float(rows[0]["t"])
    end = float(rows[-1]["t"])
    backwards = [dict(row, t=f"{end + period * (i + 1):.6f}") for i, row in enumerate(reversed(rows))]
    with open(out, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows + backwards)
    return out, {tuple(float(row[k]) for k in ("x", "y", "z", "qx", "qy", "qz", "qw")) for row in rows}


def witness_lines(path):
    lines = []
    if path.exists():
        for line in path.read_text().splitlines():
            try:
                lines.append(json.loads(line))
            except json.JSONDecodeError:
                pass  # the line being written
    return lines


def stamp_ns(values):
    stamp = values["header"]["stamp"] if "header" in values else values["stamp"]
    return stamp["sec"] * 1_000_000_000 + stamp["nanosec"]


def rate_hz(stamps):
    return (len(stamps) - 1) / ((stamps[-1] - stamps[0]) * 1e-9) if len(stamps) > 1 else 0.0


def node_config_with_visuals(directory, scene):
    """The scenario's node configuration, with the visual topics on when this cdik_node has them (`visual:`,
    checked with --check-config): the recording then has /tf, /tf_static, /robot_description and /cdik/markers
    too. Returns (path, visual topics on)."""
    path = scenario.node_config(directory, DOMAIN, scene)
    plain_config = path.read_text()
    path.write_text(plain_config + "visual: {enabled: true}\n")
    checked = subprocess.run([scenario.NODE, "--config", path, "--check-config"], capture_output=True, text=True)
    if checked.returncode != 0:
        path.write_text(plain_config)
    return path, checked.returncode == 0


def record_a_live_run(directory):
    trajectory, box_map, scene = scenario.prepare(directory)
    laps, poses = there_and_back(trajectory, directory / "there_and_back.csv")
    recording = directory / "demo.mcap"
    procs = scenario.Processes(directory)
    host = scenario.Host(env={k: v for k, v in tool_env().items() if k in ("PYTHONPATH", "CDIK_PYTHON")})
    d = str(DOMAIN)
    try:
        started_ns = time.time_ns()
        recorder = procs.start("recorder", tool_command("cdik-record") + [
            recording, "--domain", d, "--duration", RECORD_S, "--summary-json", directory / "recorder.json"], host)
        scenario.wait_for(lambda: "writing" in recorder.output(), 30, "the recorder to start", [recorder])
        # The witness leaves /parameter_events to the recorder: the node publishes its start-up event once a
        # reader of it matches (--await-parameter-event-reader), so the recorder's discovery-made reader gets it.
        witness = procs.start("witness", [scenario.PYTHON, support.HERE / "witness_node.py", "--domain", d,
                                          "--out", directory / "witness.jsonl",
                                          *[a for t in REQUIRED_TOPICS[:-1] for a in ("--topic", t)]], host)
        scenario.wait_for(lambda: "listening" in witness.output(), 30, "the witness", [witness])
        obstacle = procs.python_node("obstacle", "obstacle_node.py",
                                     ["--domain", d, "--file", box_map, "--frame-id", "world",
                                      "--summary-json", directory / "obstacle.json"], host)
        config, visuals = node_config_with_visuals(directory, scene)
        (directory / "visuals.json").write_text(json.dumps(visuals))
        node = procs.start("node", [scenario.NODE, "--config", config, "--await-parameter-event-reader", "20"], host)
        watched = [recorder, witness, obstacle, node]
        scenario.wait_for(lambda: any(line["topic"] == "/cdik/status" and line["values"]["map_version"] >= 1
                                      for line in witness_lines(directory / "witness.jsonl")), 60,
                          "the node to use the map", watched)
        operator = procs.python_node("operator", "operator_node.py",
                                     ["--domain", d, "--trajectory", laps,
                                      "--summary-json", directory / "operator.json"], host)
        assert recorder.wait(RECORD_S + 60) == 0, recorder.output()
        finished_ns = time.time_ns()
        operator.stop(signal.SIGINT)
        assert node.stop(signal.SIGINT, 20) == 0, node.output()[-3000:]
        obstacle.stop()
        witness.stop()
        (directory / "span.json").write_text(json.dumps([started_ns, finished_ns]))
        return load_result(directory)
    finally:
        procs.stop_all()


def load_result(directory):
    """What a run left in `directory` (also to check a kept run again without recording anew)."""
    _, poses = there_and_back(directory / "circumnavigation.csv", directory / "there_and_back.csv")
    return {"file": directory / "demo.mcap", "poses": poses,
            "span": tuple(json.loads((directory / "span.json").read_text())),
            "witness": witness_lines(directory / "witness.jsonl"),
            "operator": json.loads((directory / "operator.json").read_text()),
            "recorder": json.loads((directory / "recorder.json").read_text()),
            "recorder_log": (directory / "recorder.out").read_text(),
            "visuals": json.loads((directory / "visuals.json").read_text())}


def check_layout(recording, report):
    """rosbag2's layout: profile ros2, ros2msg schemas named pkg/msg/T, cdr channels with their QoS."""
    assert recording.header.profile == "ros2"
    assert "ROS_DISTRO" in recording.metadata.get("rosbag2", {}), recording.metadata
    for topic, channel in recording.channels.items():
        schema = next(s for s in recording.schemas.values() if s.id == channel.schema_id)
        assert channel.message_encoding == "cdr" and schema.encoding == "ros2msg", (topic, schema.encoding)
        assert schema.name.count("/") == 2 and "/msg/" in schema.name, schema.name
        profiles = yaml.safe_load(channel.metadata["offered_qos_profiles"])
        assert isinstance(profiles, list) and profiles, (topic, channel.metadata)
        for profile in profiles:
            assert {"history", "depth", "reliability", "durability", "deadline", "lifespan", "liveliness",
                    "liveliness_lease_duration", "avoid_ros_namespace_conventions"} <= set(profile), profile
    qos = {t: yaml.safe_load(c.metadata["offered_qos_profiles"])[0] for t, c in recording.channels.items()}
    # What cdik's writers and the Python peers offer (qos/README.md; tests/interop/nodes).
    assert qos["/arm/target_pose"]["reliability"] == 2 and qos["/arm/target_pose"]["deadline"] == {
        "sec": 0, "nsec": 12_000_000}, qos["/arm/target_pose"]
    assert qos["/cdik/joint_command"]["reliability"] == 1, qos["/cdik/joint_command"]
    assert qos["/cdik/status"]["durability"] == 1 and qos["/octomap_binary"]["durability"] == 1, qos
    report["channels"] = {t: {"type": next(s.name for s in recording.schemas.values() if s.id == c.schema_id),
                              "reliability": "reliable" if qos[t]["reliability"] == 1 else "best_effort",
                              "durability": "transient_local" if qos[t]["durability"] == 1 else "volatile",
                              "type_hash": c.metadata.get("topic_type_hash", "")}
                          for t, c in sorted(recording.channels.items())}


def check_times(recording, span, report):
    """Per topic: log times in file order never go back and lie in the recording's span; header stamps rise
    strictly; publish_time is the header stamp, taken before receipt."""
    started, finished = span
    for topic in recording.channels:
        messages = recording.on(topic)
        if not messages:
            continue  # a topic with a publisher and no message yet (cdik's parameter update results)
        log_times = [m.log_time for m in messages]
        assert log_times == sorted(log_times), f"{topic}: log times go back"
        assert started <= log_times[0] and log_times[-1] <= finished, (topic, started, log_times[0], finished)
        values = [plain(m.decoded) for m in messages]
        if "header" in values[0] or "stamp" in values[0]:
            stamps = [stamp_ns(v) for v in values]
            assert all(b > a for a, b in zip(stamps, stamps[1:])), f"{topic}: header stamps do not rise"
            assert [m.publish_time for m in messages] == stamps, f"{topic}: publish_time is not the header stamp"
            assert all(m.publish_time <= m.log_time + 2_000_000 for m in messages), f"{topic}: stamp after receipt"
            assert started <= stamps[0] and stamps[-1] <= finished, f"{topic}: stamps outside the span"
            lags = sorted((m.log_time - m.publish_time) * 1e-6 for m in messages)
            report.setdefault("receipt_after_stamp_ms (median, max)", {})[topic] = (
                round(lags[len(lags) // 2], 2), round(lags[-1], 2))
        elif topic in ("/tf", "/cdik/markers"):
            # Stamped inside: each transform's / marker's header (0: unstamped, e.g. a DELETEALL). The first of
            # each message never goes back.
            items = "transforms" if topic == "/tf" else "markers"
            inner = [stamp for stamp in (stamp_ns(v[items][0]) for v in values if v[items]) if stamp > 0]
            assert inner == sorted(inner) and started <= inner[0] and inner[-1] <= finished, topic


def check_rates(recording, result, report):
    commands = [stamp_ns(plain(m.decoded)) for m in recording.on("/cdik/joint_command")]
    statuses = [stamp_ns(plain(m.decoded)) for m in recording.on("/cdik/status")]
    poses = [stamp_ns(plain(m.decoded)) for m in recording.on("/arm/target_pose")]
    report["rates_hz (by stamp: commands, status, poses)"] = (round(rate_hz(commands), 2),
                                                               round(rate_hz(statuses), 2), round(rate_hz(poses), 2))
    assert 123.0 <= rate_hz(commands) <= 126.0, report
    assert 24.0 <= rate_hz(statuses) <= 26.0, report
    assert 120.0 <= rate_hz(poses) <= 126.0, report
    written = result["operator"]["written"]
    report["poses recorded / written by the operator"] = (len(poses), written)
    assert len(poses) >= 0.98 * written, report
    # The node commands from its start to the end of the recording: about 125 Hz of that span.
    assert (commands[-1] - commands[0]) * 1e-9 > RECORD_S - 20, "the node commanded for too short a time"


def check_values(recording, result, report):
    """Every message the witness received is in the recording (matched by stamp), with equal values; every
    recorded pose is a pose of the operator's trajectory file."""
    witnessed = {}
    for line in result["witness"]:
        witnessed.setdefault(line["topic"], {})[stamp_ns(line["values"])] = line["values"]
    matches = {}
    for topic, by_stamp in witnessed.items():
        recorded = {stamp_ns(plain(m.decoded)): plain(m.decoded) for m in recording.on(topic)}
        # The witness runs a little longer than the recorder: only what it got within the recorded stretch.
        by_stamp = {s: v for s, v in by_stamp.items() if min(recorded) <= s <= max(recorded)}
        common = set(by_stamp) & set(recorded)
        different = [s for s in common if not equal_values(by_stamp[s], recorded[s])]
        assert not different, f"{topic}: {len(different)} messages differ, e.g. {by_stamp[different[0]]} vs " \
                              f"{recorded[different[0]]}"
        matches[topic] = (len(common), len(by_stamp), len(recorded))
        assert len(common) >= 0.98 * len(by_stamp), (topic, matches[topic])
    report["matched by stamp (common, witness, recording)"] = matches
    trajectory_poses = result["poses"]
    for message in recording.on("/arm/target_pose"):
        pose = plain(message.decoded)["pose"]
        values = tuple(pose["position"][k] for k in "xyz") + tuple(pose["orientation"][k] for k in ("x", "y", "z", "w"))
        assert values in trajectory_poses, f"a recorded pose is not in the trajectory: {values}"
    for message in recording.on("/cdik/joint_command"):
        command = plain(message.decoded)
        assert command["name"] == scenario.UR_JOINTS, command["name"]
        assert len(command["position"]) == 6 and len(command["velocity"]) == 6
        assert all(math.isfinite(v) for v in command["position"] + command["velocity"])
    event = plain(recording.on("/parameter_events")[0].decoded)
    assert event["node"] == "/cdik" and event["new_parameters"], event


def equal_values(witnessed, recorded):
    """Equal field by field; byte arrays may come as bytes (mcap-ros2-support) or ints (cyclonedds)."""
    if isinstance(witnessed, dict):
        return isinstance(recorded, dict) and set(witnessed) == set(recorded) and all(
            equal_values(witnessed[k], recorded[k]) for k in witnessed)
    if isinstance(witnessed, list):
        return isinstance(recorded, list) and len(witnessed) == len(recorded) and all(
            equal_values(a, b) for a, b in zip(witnessed, recorded))
    return witnessed == recorded


def test_a_60_s_recording_of_the_node_reads_back_with_the_independent_reader(tmp_path):
    check_recording(record_a_live_run(tmp_path), tmp_path)


def check_recording(result, directory):
    recording = read_recording(result["file"])
    report = {"file_bytes": result["file"].stat().st_size,
              "span_s": round((result["span"][1] - result["span"][0]) * 1e-9, 2),
              "messages": {t: len(recording.on(t)) for t in sorted(recording.channels)},
              "payload_bytes": {t: sum(len(m.data) for m in recording.on(t)) for t in sorted(recording.channels)}}
    try:
        missing = [t for t in REQUIRED_TOPICS if t not in recording.channels]
        assert not missing, f"topics not recorded: {missing}\n{result['recorder_log']}"
        report["visual topics recorded"] = [t for t in VISUAL_TOPICS if t in recording.channels]
        if result["visuals"]:
            assert report["visual topics recorded"] == VISUAL_TOPICS, report
            assert all(recording.on(t) for t in VISUAL_TOPICS), report["messages"]
        assert {c.id: recording.statistics.channel_message_counts.get(c.id, 0) for c in recording.channels.values()} \
            == {c.id: len(recording.on(t)) for t, c in recording.channels.items()}
        checked, mismatches = reencoded_equal(recording)
        report["messages decoded and re-encoded to the stored bytes"] = checked
        assert checked == len(recording.messages) and not mismatches, mismatches[:5]
        check_layout(recording, report)
        check_times(recording, result["span"], report)
        check_rates(recording, result, report)
        check_values(recording, result, report)
    finally:
        print("recording:", json.dumps(report, indent=1))
        (directory / "report.json").write_text(json.dumps(report, indent=1))
