"""cdik-replay plays a recording back into DDS: the same messages, at the original timing, on the recorded QoS.

A sample publisher (poses at 125 Hz best effort with a 12 ms deadline, status at 25 Hz reliable and latched, a
latched map) is recorded by cdik-record (DDS domain 231). cdik-replay then plays the file into the same domain
and a subscriber in this process checks: every status and the map arrive with the recorded values, the poses
too (best effort: at least 99 %), spaced as recorded; the replay's writers offer what the original publishers
offered (discovery's view of them). A second replay at 4x with --restamp and --topic plays only the poses, in a
quarter of the time, their stamps moved by one constant offset to the replay's time. The visual topics' types
are recorded with no code of their own.
"""
import subprocess
import sys
import time

import pytest
import yaml

import recorder_support as support
from common import take_valid
from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication
from cyclonedds.core import Policy
from cyclonedds.domain import DomainParticipant
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from recorder_support import plain, read_recording, reencoded_equal, tool_command, tool_env
from ros2_types import Octomap, PoseStamped, Status, default_qos, latched_qos, sensor_data_qos

DOMAIN = 231


def stamp_ns(values):
    return values["header"]["stamp"]["sec"] * 1_000_000_000 + values["header"]["stamp"]["nanosec"]


def record_sample_traffic(directory):
    recording = directory / "sample.mcap"
    recorder = subprocess.Popen(tool_command("cdik-record") + [str(recording), "--domain", str(DOMAIN),
                                                               "--duration", "30"],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=tool_env())
    try:
        publisher = subprocess.run([sys.executable, str(support.HERE / "sample_publisher.py"), "--domain",
                                    str(DOMAIN), "--duration", "4"], capture_output=True, text=True, timeout=60,
                                   env=tool_env())
        assert publisher.returncode == 0, publisher.stdout + publisher.stderr
        time.sleep(0.5)
    finally:
        recorder.terminate()
        output, _ = recorder.communicate(timeout=30)
    assert recorder.returncode == 0, output
    return recording


class Subscriber:
    """This process's subscriber of the replayed topics: every sample with its receipt time (monotonic s)."""

    def __init__(self, participant):
        self.readers = {
            "/arm/target_pose": DataReader(participant, Topic(participant, "rt/arm/target_pose", PoseStamped),
                                           qos=sensor_data_qos(depth=2000)),
            "/cdik/status": DataReader(participant, Topic(participant, "rt/cdik/status", Status),
                                       qos=default_qos(1000)),
            "/octomap_binary": DataReader(participant, Topic(participant, "rt/octomap_binary", Octomap),
                                          qos=latched_qos()),
        }
        self.received = {topic: [] for topic in self.readers}
        self.participant = participant
        self.publications = BuiltinDataReader(participant, BuiltinTopicDcpsPublication)
        self.offered = {}  # ROS topic -> the QoS its (replay's) publisher offers, as discovery shows it

    def poll(self):
        for endpoint in self.publications.take(N=64):
            topic = getattr(endpoint, "topic_name", None)
            if topic and topic.startswith("rt/") and endpoint.participant_key != self.participant.guid:
                self.offered[topic[2:]] = endpoint.qos
        now = time.monotonic()
        for topic, reader in self.readers.items():
            for sample in take_valid(reader, 512):
                self.received[topic].append((now, plain(sample)))


def replay(args, subscriber, timeout=60):
    process = subprocess.Popen(tool_command("cdik-replay") + [str(a) for a in args], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, env=tool_env())
    deadline = time.monotonic() + timeout
    while process.poll() is None and time.monotonic() < deadline:
        subscriber.poll()
        time.sleep(0.001)
    if process.poll() is None:
        process.kill()
    output = process.communicate()[0]
    subscriber.poll()
    assert process.returncode == 0, output
    return output


def test_a_replay_delivers_the_recorded_messages_with_their_timing_and_qos(tmp_path):
    recording_path = record_sample_traffic(tmp_path)
    recorded = read_recording(recording_path)
    poses = recorded.on("/arm/target_pose")
    statuses = recorded.on("/cdik/status")
    assert len(poses) >= 490 and len(statuses) >= 98 and len(recorded.on("/octomap_binary")) == 1, {
        t: len(recorded.on(t)) for t in recorded.channels}
    participant = DomainParticipant(DOMAIN)
    subscriber = Subscriber(participant)
    output = replay([recording_path, "--domain", DOMAIN, "--wait-for-subscribers", 10, "--linger", 1], subscriber)

    # The same messages.
    for topic, minimum in (("/cdik/status", 1.0), ("/octomap_binary", 1.0), ("/arm/target_pose", 0.99)):
        expected = {stamp_ns(plain(m.decoded)): plain(m.decoded) for m in recorded.on(topic)}
        got = {stamp_ns(values): values for _, values in subscriber.received[topic]}
        common = set(expected) & set(got)
        assert len(common) >= minimum * len(expected), (topic, len(common), len(expected), output)
        assert all(expected[s] == got[s] for s in common), topic
    # The original timing: the poses' receipt times spaced as their recorded log times.
    first = {stamp_ns(plain(m.decoded)): m.log_time for m in poses}
    arrivals = sorted(((t, stamp_ns(values)) for t, values in subscriber.received["/arm/target_pose"]),
                      key=lambda arrival: arrival[0])
    played_span = arrivals[-1][0] - arrivals[0][0]
    recorded_span = (first[arrivals[-1][1]] - first[arrivals[0][1]]) * 1e-9
    gaps = sorted(b[0] - a[0] for a, b in zip(arrivals, arrivals[1:]))
    print(f"replay 1x: {len(arrivals)} poses over {played_span:.3f} s (recorded {recorded_span:.3f} s), "
          f"median gap {gaps[len(gaps) // 2] * 1e3:.2f} ms")
    assert abs(played_span - recorded_span) <= 0.05 * recorded_span + 0.02
    assert 0.006 <= gaps[len(gaps) // 2] <= 0.010
    # The recorded QoS, as the replay's writers offer it.
    pose_qos, status_qos = subscriber.offered.get("/arm/target_pose"), subscriber.offered.get("/cdik/status")
    assert pose_qos is not None and status_qos is not None, output
    assert "BestEffort" in str(pose_qos[Policy.Reliability]) and pose_qos[Policy.Deadline].deadline == 12_000_000
    assert "Reliable" in str(status_qos[Policy.Reliability])
    assert "TransientLocal" in str(status_qos[Policy.Durability])


def test_a_faster_restamped_replay_of_one_topic(tmp_path):
    recording_path = record_sample_traffic(tmp_path)
    poses = read_recording(recording_path).on("/arm/target_pose")
    participant = DomainParticipant(DOMAIN)
    subscriber = Subscriber(participant)
    started_ns = time.time_ns()
    replay([recording_path, "--domain", DOMAIN, "--wait-for-subscribers", 10, "--rate", 4, "--restamp",
            "--topic", "/arm/target_pose", "--linger", 0.5], subscriber)
    assert not subscriber.received["/cdik/status"] and not subscriber.received["/octomap_binary"]
    by_x = {plain(m.decoded)["pose"]["position"]["x"]: m for m in poses}
    arrivals = sorted(subscriber.received["/arm/target_pose"], key=lambda arrival: arrival[0])
    assert len(arrivals) >= 0.99 * len(poses)
    shifts = {stamp_ns(values) - stamp_ns(plain(by_x[values["pose"]["position"]["x"]].decoded))
              for _, values in arrivals}
    assert len(shifts) == 1, "the stamps were not moved by one offset"
    shift = shifts.pop()
    assert stamp_ns(arrivals[0][1]) >= started_ns - 1_000_000 and shift > 0
    played_span = arrivals[-1][0] - arrivals[0][0]
    recorded_span = (by_x[arrivals[-1][1]["pose"]["position"]["x"]].log_time -
                     by_x[arrivals[0][1]["pose"]["position"]["x"]].log_time) * 1e-9
    print(f"replay 4x: {len(arrivals)} poses over {played_span:.3f} s (recorded {recorded_span:.3f} s)")
    assert played_span == pytest.approx(recorded_span / 4, rel=0.15, abs=0.05)


def test_the_visual_topics_are_recorded_by_their_names_and_types(tmp_path):
    """No code per type: /robot_description (latched, published before the recorder starts), /tf, /tf_static
    and /cdik/markers are recorded because their types are in idl/, and decode with the independent reader."""
    from cdik_recorder.dds_types import DdsTypes
    from cdik_recorder.idl_model import TypeRegistry
    from cdik_recorder.locations import default_idl_roots
    from cyclonedds.pub import DataWriter
    from ros2_types import latched_qos as latched
    types = DdsTypes(TypeRegistry.load(*default_idl_roots()))
    String, TFMessage, MarkerArray = (types.for_ros_name(n) for n in (
        "std_msgs/msg/String", "tf2_msgs/msg/TFMessage", "visualization_msgs/msg/MarkerArray"))
    TransformStamped, Marker = types.for_ros_name("geometry_msgs/msg/TransformStamped"), types.for_ros_name(
        "visualization_msgs/msg/Marker")
    participant = DomainParticipant(DOMAIN)
    writers = {topic: DataWriter(participant, Topic(participant, "rt" + topic, cls), qos=qos)
               for topic, cls, qos in (("/robot_description", String, latched()),
                                       ("/tf_static", TFMessage, latched()),
                                       ("/tf", TFMessage, default_qos(100)),
                                       ("/cdik/markers", MarkerArray, default_qos(10)))}
    urdf = "<robot name='ur10e'><link name='base_link'/></robot>"
    writers["/robot_description"].write(String(data=urdf))
    static = TFMessage(transforms=[TransformStamped(child_frame_id="box")])
    static.transforms[0].header.frame_id = "world"
    static.transforms[0].transform.translation.x = 0.25
    writers["/tf_static"].write(static)
    recording = tmp_path / "visual.mcap"
    recorder = subprocess.Popen(tool_command("cdik-record") + [str(recording), "--domain", str(DOMAIN)],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=tool_env())
    try:
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and not all(
                w.get_publication_matched_status().current_count for w in writers.values()):
            time.sleep(0.02)
        for i in range(20):
            frame = TFMessage(transforms=[TransformStamped(child_frame_id="tool0")])
            frame.transforms[0].header.stamp.sec = 1000 + i
            frame.transforms[0].transform.rotation.w = 1.0
            frame.transforms[0].transform.translation.z = 0.01 * i
            writers["/tf"].write(frame)
            if i % 4 == 0:
                marker = Marker(ns="contacts", id=i, type=0, text=f"{i} mm")
                marker.header.stamp.sec = 1000 + i
                marker.color.r = 1.0
                writers["/cdik/markers"].write(MarkerArray(markers=[marker]))
            time.sleep(0.01)
        for writer in writers.values():
            writer.wait_for_acks(int(5e9))
        time.sleep(0.3)
    finally:
        recorder.terminate()
        output = recorder.communicate(timeout=30)[0]
    assert recorder.returncode == 0, output
    read = read_recording(recording)
    counts = {t: len(read.on(t)) for t in read.channels}
    assert counts == {"/robot_description": 1, "/tf_static": 1, "/tf": 20, "/cdik/markers": 5}, (counts, output)
    assert plain(read.on("/robot_description")[0].decoded)["data"] == urdf
    assert plain(read.on("/tf_static")[0].decoded)["transforms"][0]["transform"]["translation"]["x"] == 0.25
    assert [plain(m.decoded)["transforms"][0]["transform"]["translation"]["z"] for m in read.on("/tf")] == [
        0.01 * i for i in range(20)]
    markers = [plain(m.decoded)["markers"][0] for m in read.on("/cdik/markers")]
    assert [(m["id"], m["text"], m["color"]["r"]) for m in markers] == [(i, f"{i} mm", 1.0) for i in range(0, 20, 4)]
    qos = {t: yaml.safe_load(c.metadata["offered_qos_profiles"])[0] for t, c in read.channels.items()}
    assert qos["/robot_description"]["durability"] == 1 and qos["/tf"]["durability"] == 2
    assert reencoded_equal(read) == (len(read.messages), [])
