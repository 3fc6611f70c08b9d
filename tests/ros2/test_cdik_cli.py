"""The real cdik_node, with its DEFAULT configuration, against real ROS 2 (Humble and Jazzy, rmw_fastrtps_cpp and
rmw_cyclonedds_cpp): what issue 11 promises a ROS 2 user, checked on the printed output, not only on exit codes.

- test_ros2_cli_against_the_node[distro-rmw] (point 3): ros2 node/topic/param/service verbs on /cdik; a parameter
  set is adopted by the loop within 2 cycles (/cdik/status, read by an rclpy subscriber through cdik_msgs).
- test_jazzy_fastrtps_beside_the_node (point 0): a Jazzy rmw_fastrtps_cpp node and `ros2 topic list` on their default
  transports (shared memory on, Fast DDS 2.14) beside the node on the same /dev/shm: the node survives, keeps 125 Hz
  and the Jazzy node gets its commands. test_jazzy_fastrtps_crash_demo (only with CDIK_ROS2_CRASH_DEMO=1) shows the
  same test failing when the node is put on shared memory (cdik_participant_shm_udp).
- test_ros_defaults_drive_the_node[distro-rmw] (point 1): a default-QoS rclpy publisher and `ros2 topic pub` (stamp
  0) drive the node; default rclpy subscriptions get commands at 125 Hz and status; a publisher offering the 12 ms
  deadline is deadline-monitored, a default one is not.
- test_every_fresh_client_gets_a_reply[distro-rmw]: 20 `ros2 service call`s, each from a new process, all answered
  with no retry (rmw_cyclonedds clients lost replies until the first reply to each got a heartbeat ahead of it).

Each case runs in its own network + mount namespace with a private /dev/shm (run_ros2_pytest.sh; ctest does) and
starts one cdik_node. "Default configuration": the node's file holds dds.domain_id and startup settings only, never
a participant profile.
"""
import concurrent.futures
import csv
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import ros2_support as ros2  # noqa: E402

NODES = HERE / "nodes"
CDIK_MSGS = ros2.REPO_DIR / "components" / "msgs" / "ros2" / "cdik_msgs"
COMBOS = [(distro, rmw) for distro in ros2.DISTROS for rmw in ros2.RMWS]
SHORT = {"rmw_fastrtps_cpp": "fastrtps", "rmw_cyclonedds_cpp": "cyclonedds"}
IDS = [f"{d}-{SHORT[r]}" for d, r in COMBOS]
# Domains of their own (the harness uses 60-89): cases run without a namespace (plain pytest) stay apart too.
DOMAIN_CLI, DOMAIN_BESIDE, DOMAIN_CRASH, DOMAIN_ACROSS, DOMAIN_DEFAULTS, DOMAIN_SPIN = 100, 110, 111, 112, 120, 124

# --spin-time of the graph verbs, by attempt. Measured time for a new rclpy node to see /cdik in its graph (8 runs
# each, with the graph writer's 100 ms heartbeats): Humble rmw_cyclonedds 0.06-1.04 s (a plain rclpy node on Humble's
# rmw_fastrtps, the same Fast DDS 2.9.1: 0.06-3.04 s); Humble rmw_fastrtps 0.07-2.27 s, 2 runs over 1 s; Jazzy
# rmw_fastrtps 0.12-2.35 s, 3 over 0.5 s. A `ros2 param` verb spins twice (one node to find the name, one to call),
# so each try costs twice its spin: short first tries, longer retries.
SPINS = {("humble", "rmw_fastrtps_cpp"): (1.0, 2.0, 3.0), ("humble", "rmw_cyclonedds_cpp"): (1.0, 2.0, 3.0),
         ("jazzy", "rmw_fastrtps_cpp"): (0.5, 1.5, 3.0), ("jazzy", "rmw_cyclonedds_cpp"): (1.0, 2.0, 3.0)}
UR_JOINTS = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
             "wrist_3_joint"]
PARAMETER_SERVICES = {"describe_parameters": "DescribeParameters", "get_parameter_types": "GetParameterTypes",
                      "get_parameters": "GetParameters", "list_parameters": "ListParameters",
                      "set_parameters": "SetParameters", "set_parameters_atomically": "SetParametersAtomically"}
LOOP_HZ = 125.0
STDERR_MARK = "\n[stderr]\n"  # between a command's stdout and stderr in what Cli.run hands to its checks
RATE_RANGE = (115.0, 135.0)  # "≈ 125 Hz": a host stall may cost a few samples of a window, never 8 %
TRACKING, HOLDING = 1, 2
# The first sample of the paper's circumnavigation on ur10e_box (what cdik-operator sends first and what the interop
# scenario starts from), in the scene frame "world": reachable and collision-free. Read from the tool when it is
# built; this copy (`cdik-circumnavigation --out f.csv`, first row) is the fallback.
START_POSE_FALLBACK = (0.18, -0.68, -0.18, 0.707106781187, 0.0, 0.0, 0.707106781187)


# ----------------------------------------------------------------------------------------------------- helpers

def start_pose(tmp_path):
    """(x, y, z, qx, qy, qz, qw) of the circumnavigation's first sample for chain 'arm'."""
    tool = Path(os.environ.get("CDIK_CIRCUMNAVIGATION_EXE") or
                ros2.build_dir() / "components" / "tools" / "cdik-circumnavigation")
    if not tool.is_file():
        return START_POSE_FALLBACK
    out = tmp_path / "circumnavigation.csv"
    subprocess.run([str(tool), "--out", str(out)], check=True, capture_output=True, timeout=30)
    with open(out, newline="") as handle:
        row = next(r for r in csv.DictReader(handle) if r["chain"] == "arm")
    return tuple(float(row[k]) for k in ("x", "y", "z", "qx", "qy", "qz", "qw"))


class DefaultCdikNode(ros2.CdikNode):
    """cdik_node on its DEFAULT configuration: the file names the domain (and startup settings a case needs) and
    nothing else, so the default participant profile is the one that runs (the harness's CdikNode always names
    one)."""

    def __init__(self, domain_id, log_dir, extra_yaml="", prefix=()):
        super().__init__(domain_id, log_dir, prefix=prefix)
        self.config.write_text(f"dds: {{domain_id: {int(domain_id)}}}\n{extra_yaml}")
        assert "participant_profile" not in self.config.read_text()


def node_state(node):
    """One line on whether cdik_node still runs, with its log's tail when it does not (an abort shows there)."""
    code = node.child.poll()
    if code is None:
        return "cdik_node is running"
    tail = "\n".join(node.output().splitlines()[-15:])
    return f"cdik_node EXITED with {code} ({'SIGABRT' if code == -signal.SIGABRT else 'see log'}):\n{tail}"


def built_cdik_msgs(build):
    """cdik_msgs built on the tree: the same work folder and arguments as components/msgs/ros2/test_ros2_package.py,
    so the install it left is reused (build_ros2_package returns at once when nothing changed)."""
    return ros2.build_ros2_package(build, CDIK_MSGS, ros2.build_dir() / "ros2-packages" / build.distro / "cdik_msgs")


class Cli:
    """`ros2 ...` against the node, retried until its output is what the check wants: discovery is not instant.
    Graph verbs get a --spin-time that grows with each attempt (`spins`). Every run is bounded by a timeout; every
    output is kept for the report, failed attempts too."""

    def __init__(self, env, node, label, spins):
        self.env, self.node, self.label, self.spins = env, node, label, spins
        # Verbs that take --no-daemon take --spin-time too (both come from ros2cli.node.strategy.add_arguments).
        self.spin_verbs = ros2._no_daemon_verbs(env.build.prefix)
        self.transcript = []  # (command, seconds, attempt, output) of each accepted run
        self.retries = []     # (command, seconds, first line of output) of each attempt that was not accepted

    def run(self, args, accept, what, deadline_s=30.0, timeout=20.0, retry_if=lambda text: True):
        """Runs `ros2 args` until accept(stdout + stderr) is true; returns that text. Retries while retry_if(text)
        and the command ended by itself (a command killed by the timeout, e.g. waiting for a reply that was lost, is
        a failure, not retried). AssertionError with the last output and the node's state otherwise."""
        key = tuple(a for a in args if not a.startswith("-"))[:2]
        end = time.monotonic() + deadline_s
        attempt, done, text = 0, None, ""
        while True:
            spin = self.spins[min(attempt, len(self.spins) - 1)]
            full = [*args, "--spin-time", str(spin)] if key in self.spin_verbs else list(args)
            started = time.monotonic()
            done = self.env.ros2(full, timeout=timeout)
            elapsed = time.monotonic() - started
            attempt += 1
            # Some verbs print their verdict on stderr (`param set`'s "Setting parameter failed: ..."): both count.
            text = done.stdout + (STDERR_MARK + done.stderr if done.stderr.strip() else "")
            if accept(text):
                self.transcript.append((f"ros2 {' '.join(full)}", elapsed, attempt, text))
                return text
            first_line = ((done.stdout.strip() or done.stderr.strip()).splitlines() or [""])[0]
            self.retries.append((f"ros2 {' '.join(full)}", elapsed, f"rc {done.returncode}: {first_line}"))
            # Killed by the timeout: the command waited for something that never came (a reply, a message). That
            # is the failure to report, not a discovery delay to retry.
            killed = done.returncode == ros2.TIMEOUT_RC
            if time.monotonic() > end or self.node.child.poll() is not None or killed or not retry_if(text):
                break
        raise AssertionError(f"{self.label}: {what}: `ros2 {' '.join(map(str, done.args[1:]))}` after {attempt} "
                             f"attempt(s), rc {done.returncode}\noutput:\n{text}\n{node_state(self.node)}")


def run_checks(label, checks, workers=4):
    """Runs the independent checks {name: fn} in parallel (the CLI spends its time waiting for discovery, not on
    the CPU) and reports every failure together, so one run shows all that is broken."""
    failures = []
    with concurrent.futures.ThreadPoolExecutor(workers) as pool:
        futures = {pool.submit(fn): name for name, fn in checks.items()}
        for future in concurrent.futures.as_completed(futures):
            error = future.exception()
            if error is not None:
                failures.append(f"--- {futures[future]}: {type(error).__name__}: {error}")
    assert not failures, f"{label}: {len(failures)} of {len(checks)} checks failed:\n" + "\n".join(failures)


def stdout_of(text):
    """The stdout part of what Cli.run returns."""
    return text.split(STDERR_MARK)[0]


def yaml_dict(text):
    """`text` as a YAML mapping ({} when it is none: a check then simply does not accept it)."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError:
        return {}
    return data if isinstance(data, dict) else {}


def sections(text):
    """`ros2 node info` output as {section: [lines]} ("Subscribers", "Publishers", "Service Servers", ...)."""
    found, current = {}, None
    for line in text.splitlines():
        header = re.match(r"^  (\w[\w ]*):\s*$", line)
        if header:
            current = found.setdefault(header.group(1), [])
        elif current is not None and line.strip():
            current.append(line.strip())
    return found


def records(child, kind):
    """The JSON lines of kind `kind` a monitor (nodes/cdik_monitor.py) printed so far."""
    out = []
    for line in child.stdout_path.read_text(errors="replace").splitlines():
        if line.startswith("{"):
            try:
                record = json.loads(line)
            except ValueError:  # a line being written right now
                continue
            if record.get("kind") == kind:
                out.append(record)
    return out


def wait_record(child, kind, predicate, timeout, what):
    """The first record of `kind` that satisfies predicate (polled); AssertionError with the last ones if none."""
    deadline = time.monotonic() + timeout
    while True:
        for record in records(child, kind):
            if predicate(record):
                return record
        if time.monotonic() > deadline or child.poll() is not None:
            last = records(child, kind)[-3:]
            raise AssertionError(f"{what}: no {kind} record within {timeout} s; last: {last}\n"
                                 f"monitor output tail: {child.output()[-1500:]}")
        time.sleep(0.05)


def command_rate(child, window_s):
    """Commands per second the monitor received over the next `window_s` s (its summaries' counts and times):
    waits that long. Returns (rate, first summary, last summary)."""
    first = records(child, "commands")[-1]
    time.sleep(window_s)
    last = records(child, "commands")[-1]
    span = last["t"] - first["t"]
    assert span > 0.5 * window_s, f"monitor summaries stalled: {first} .. {last}"
    return (last["count"] - first["count"]) / span, first, last


def received_share(child, first, last):
    """Commands the monitor received between two of its summaries, as a share of the commands the node wrote
    meanwhile (one per loop cycle: the cycle counts of the statuses nearest to the two summaries, corrected by
    125 Hz for the time between each status and its summary)."""
    statuses = records(child, "status")
    assert statuses, "no status received"
    near = [min(statuses, key=lambda r, t=summary["t"]: abs(r["t"] - t)) for summary in (first, last)]
    written = (near[1]["cycle_count"] - near[0]["cycle_count"]) + LOOP_HZ * (
        (last["t"] - near[1]["t"]) - (first["t"] - near[0]["t"]))
    return (last["count"] - first["count"]) / written, near


def status_now(child, after_t, what, timeout=3.0):
    """The first status the monitor received after monotonic time after_t."""
    return wait_record(child, "status", lambda r: r["t"] > after_t, timeout, what)


# ------------------------------------------------------------------------------------------ point 3: the CLI

@pytest.mark.parametrize("distro,rmw", COMBOS, ids=IDS)
def test_ros2_cli_against_the_node(distro, rmw, tmp_path):
    build = ros2.require_ros2(distro)
    ros2.require_cdik("cdik_node")
    install = built_cdik_msgs(build)
    label = f"{distro}/{rmw}"
    domain = DOMAIN_CLI + COMBOS.index((distro, rmw))
    load_file = tmp_path / "clearance.yaml"
    load_file.write_text("/cdik:\n  ros__parameters:\n    clearance: 0.015\n")
    # No wait for operator poses: the loop runs (and publishes) at once.
    with DefaultCdikNode(domain, tmp_path / "cdik", "startup: {first_pose_wait: 0.0}\n") as node, \
            ros2.Ros2Env(build, rmw, domain, tmp_path / "ros", overlays=[install]) as env:
        monitor = env.python(NODES / "cdik_monitor.py", ["--status"], name="monitor")  # starts while the node does
        ros2.wait_for_output(node.child, r"loop running", 15)
        assert re.search(r"\(profile cdik_participant, ", node.output()), "the default profile runs:\n" + node.output()
        ros2.wait_for_output(monitor, f"monitor up: rmw {rmw}", 20)
        cli = Cli(env, node, label, SPINS[(distro, rmw)])
        cli.run(["node", "list"], lambda out: "/cdik" in out.split(), "`ros2 node list` shows /cdik", 30)

        def node_info():
            expected = {
                "Publishers": ["/cdik/joint_command: sensor_msgs/msg/JointState",
                               "/cdik/status: cdik_msgs/msg/Status",
                               "/parameter_events: rcl_interfaces/msg/ParameterEvent"],
                "Subscribers": ["/arm/target_pose: geometry_msgs/msg/PoseStamped",
                                "/octomap_binary: octomap_msgs/msg/Octomap"],
                "Service Servers": [f"/cdik/{name}: rcl_interfaces/srv/{kind}"
                                    for name, kind in PARAMETER_SERVICES.items()]}
            cli.run(["node", "info", "/cdik"],
                    lambda out: all(set(lines) <= set(sections(out).get(part, []))
                                    for part, lines in expected.items()),
                    "`ros2 node info /cdik` lists its publishers, subscribers and the six parameter services")

        def topic_list():
            wanted = {**ros2.CDIK_TOPICS, "/parameter_events": "rcl_interfaces/msg/ParameterEvent",
                      "/octomap_binary": "octomap_msgs/msg/Octomap"}
            cli.run(["topic", "list", "-t"],
                    lambda out: all(f"{name} [{kind}]" in out.splitlines() for name, kind in wanted.items()),
                    "`ros2 topic list -t` names cdik's topics with their types")

        def topic_info():
            def good(out):
                gid = re.search(r"^GID: ([0-9a-f.]+)$", out, flags=re.M)
                lines = set(out.splitlines())
                fixed = {"Publisher count: 1", "Node name: cdik", "Node namespace: /",
                         "Topic type: sensor_msgs/msg/JointState", "Endpoint type: PUBLISHER",
                         "  Reliability: RELIABLE", "  Durability: VOLATILE", "  Deadline: 12000000 nanoseconds"}
                # Humble's rmw Gid is 24 bytes, Jazzy's 16 (the node announces each distro's layout).
                if not (fixed <= lines and gid and len(gid.group(1).split(".")) == (24 if distro == "humble" else 16)):
                    return False
                if distro == "jazzy":  # Jazzy shows the endpoint's type hash: it must be ROS 2's own for the type
                    return f"Topic type hash: {jazzy_type_hash(build, 'sensor_msgs/msg/JointState')}" in lines
                return True
            cli.run(["topic", "info", "-v", "/cdik/joint_command"], good,
                    "`ros2 topic info -v /cdik/joint_command`: node cdik, RELIABLE, 12 ms deadline, Gid layout, "
                    "type hash (Jazzy)")

        def topic_echo():
            def good(out):
                # The message is the YAML document from "header:" to "---" (Jazzy's echo may print "A message was
                # lost!!!" before it: the RELIABLE KEEP_LAST 1 writer replaces a sample not yet acknowledged).
                document = stdout_of(out)
                document = document[document.find("header:"):].split("\n---")[0] if "header:" in document else ""
                message = yaml_dict(document)
                return (isinstance(message, dict) and message.get("name") == UR_JOINTS
                        and len(message.get("position") or []) == 6
                        and all(isinstance(v, float) and math.isfinite(v) for v in message["position"]))
            # The type named: echo subscribes at once (no wait for the topic's type to be discovered).
            cli.run(["topic", "echo", "--once", "/cdik/joint_command", "sensor_msgs/msg/JointState"], good,
                    "`ros2 topic echo --once /cdik/joint_command` prints the six joint names and positions")

        def topic_hz():
            # topic hz never ends by itself: SIGINT after a few seconds, as a user's ^C.
            done = ros2.run(["timeout", "-s", "INT", "4.5", "ros2", "topic", "hz", "/cdik/joint_command"], 20,
                            env=env.env)
            rates = [float(r) for r in re.findall(r"average rate: ([0-9.]+)", done.stdout)]
            windows = [int(w) for w in re.findall(r"window: (\d+)", done.stdout)]
            assert rates and windows and windows[-1] >= 250, f"too few samples:\n{done.stdout}\n{done.stderr}"
            assert RATE_RANGE[0] <= rates[-1] <= RATE_RANGE[1], f"average rate {rates[-1]}:\n{done.stdout}"
            cli.transcript.append(("ros2 topic hz /cdik/joint_command (4.5 s)", 4.5, 1, done.stdout))

        def service_list():
            cli.run(["service", "list", "-t"],
                    lambda out: all(f"/cdik/{name} [rcl_interfaces/srv/{kind}]" in out.splitlines()
                                    for name, kind in PARAMETER_SERVICES.items()),
                    "`ros2 service list -t` lists the six /cdik parameter services with their types")

        def param_list():
            cli.run(["param", "list", "/cdik"],
                    lambda out: {"clearance", "hold_timeout", "loop_rate"} <= {w.strip() for w in out.splitlines()},
                    "`ros2 param list /cdik` lists clearance (and the other controller parameters)")

        def param_describe():
            expected = ["Parameter name: clearance", "  Type: double",
                        "  Description: rho_0: minimum distance kept between robot links and obstacles",
                        "    Min value: 0.0", "    Max value: 0.5"]
            cli.run(["param", "describe", "/cdik", "clearance"],
                    lambda out: all(line in out.splitlines() for line in expected),
                    "`ros2 param describe /cdik clearance`: type, description and range")

        def service_call(value):
            # `ros2 service call` waits for the service, then sends one request and waits for its reply without a
            # time limit: only the wait for the service is retried; a request without a reply is a failure.
            return cli.run(["service", "call", "/cdik/get_parameters", "rcl_interfaces/srv/GetParameters",
                            "{names: [clearance]}"],
                           lambda out: re.search(rf"ParameterValue\(type=3, .*double_value={value},", out) is not None,
                           f"`ros2 service call /cdik/get_parameters` prints clearance {value}", timeout=15,
                           retry_if=lambda out: "making request" not in out)

        def adopted(change):
            record = wait_record(monitor, "status", lambda r: r["parameter_change"] >= change, 5,
                                 f"{label}: /cdik/status reports parameter change {change}")
            assert record["parameter_change"] == change, f"one change per accepted set, none for refused: {record}"
            delay = record["parameter_adopted_cycle"] - record["parameter_received_cycle"]
            assert 0 <= delay <= 2, f"{label}: change {change} adopted {delay} cycles after its receipt: {record}"
            return record

        def parameter_round_trip():
            # One sequence (each step depends on the value the one before left); independent steps run together.
            service_call("0.01")  # the start-up value, through the plain service
            cli.run(["param", "set", "/cdik", "clearance", "0.02"], lambda out: "Set parameter successful" in out,
                    "`ros2 param set /cdik clearance 0.02` succeeds")
            adopted(1)
            assert re.search(r"/cdik: clearance = 0\.02 \(set_parameters\)", node.output()), node.output()

            def refused_set():
                text = cli.run(["param", "set", "/cdik", "clearance", "0.9"],
                               lambda out: "Setting parameter failed" in out, "a set out of range is refused")
                assert "out of the allowed range [0, 0.5]" in text, f"the reason is printed:\n{text}"
            # The reads run beside the refused set: whichever comes first, they must show 0.02 (and adopted(2) below
            # proves that the refused set never became a change).
            run_checks(f"{label} after the set", {
                "refused set": refused_set,
                "param get": lambda: cli.run(["param", "get", "/cdik", "clearance"],
                                             lambda out: "Double value is: 0.02" in out,
                                             "`ros2 param get` reads the new clearance back"),
                "param dump": lambda: cli.run(["param", "dump", "/cdik"],
                                              lambda out: yaml_dict(stdout_of(out)).get("/cdik", {})
                                              .get("ros__parameters", {}).get("clearance") == 0.02,
                                              "`ros2 param dump /cdik` prints YAML with clearance 0.02"),
                "service call": lambda: service_call("0.02")})
            cli.run(["param", "load", "/cdik", str(load_file)],
                    lambda out: "Set parameter clearance successful" in out, "`ros2 param load` sets clearance")
            adopted(2)
            cli.run(["param", "get", "/cdik", "clearance"], lambda out: "Double value is: 0.015" in out,
                    "`ros2 param get` shows the loaded clearance")

        # The longest sequence first, so that it starts at once.
        run_checks(label, {"parameter round trip": parameter_round_trip, "topic hz": topic_hz,
                           "node info": node_info, "topic list": topic_list, "topic info": topic_info,
                           "topic echo": topic_echo, "service list": service_list, "param list": param_list,
                           "param describe": param_describe}, workers=5)
        assert node.child.poll() is None, node_state(node)
        print(f"\n{label}: the CLI against cdik_node")
        for command, elapsed, attempts, out in cli.transcript:
            print(f"$ {command}   [{elapsed:.1f} s, attempt {attempts}]\n" +
                  "\n".join("    " + line for line in out.splitlines()[:14]))
        for command, elapsed, first_line in cli.retries:
            print(f"(retried: $ {command}   [{elapsed:.1f} s]: {first_line})")


def jazzy_type_hash(build, type_name):
    """ROS 2's RIHS01 hash of a message type, as rosidl wrote it into the tree (share/<pkg>/msg/<T>.json)."""
    package, _, name = type_name.split("/")
    data = json.loads((build.prefix / "share" / package / "msg" / f"{name}.json").read_text())
    return next(h["hash_string"] for h in data["type_hashes"] if h["type_name"] == type_name)


@pytest.mark.parametrize("distro,rmw", COMBOS, ids=IDS)
def test_every_fresh_client_gets_a_reply(distro, rmw, tmp_path):
    # `ros2 service call` from a new process, 20 times: every request must be answered, no retry. Before the
    # heartbeat ahead of the first reply to a Cyclone client (ros_dds/service_server.hpp), Humble's rmw_cyclonedds
    # lost 9 of 75 and 1 of 40 replies, Jazzy's 1 of 20 (the capture: reply acknowledged by the client's
    # participant, never delivered); after it 100 of 100 (Humble) and 60 of 60 (Jazzy). Fast DDS clients never
    # lost one (35 of 35). 20 calls catch the old loss rate in roughly 4 runs of 10 on Humble: a regression test,
    # not a proof.
    def outcome(done):
        if "double_value=0.01" in done.stdout:
            return "ok"
        return "no reply" if "making request" in done.stdout else f"rc {done.returncode}"

    _every_fresh_process_succeeds(distro, rmw, tmp_path, DOMAIN_CLI + 4, 20, timeout=8, outcome=outcome,
                                  args=["service", "call", "/cdik/get_parameters",
                                        "rcl_interfaces/srv/GetParameters", "{names: [clearance]}"])


@pytest.mark.parametrize("distro,rmw", COMBOS, ids=IDS)
def test_fresh_cli_finds_the_node_with_the_default_spin(distro, rmw, tmp_path):
    # `ros2 param get /cdik clearance` from a new process with ROS 2's default spin (0.5 s, no --spin-time), 12
    # times: every one must find the node and read the value, no retry. Before cdik repeated its first SEDP
    # heartbeats to each new peer (ros_dds/src/sedp_heartbeat_repeater.hpp), Humble's rmw_cyclonedds said "Node not
    # found" in 4 of 15 such runs (a dropped heartbeat, then Fast DDS 2.9's 1 s heartbeat period): 12 in a row
    # passed about 1 run in 40. After: 20 of 20 on each distro x RMW.
    def outcome(done):
        if re.search(r"Double value is: 0\.01\b", done.stdout):
            return "ok"
        text = done.stdout + done.stderr
        return "node not found" if "Node not found" in text else f"rc {done.returncode}: {text.strip()[:120]}"

    _every_fresh_process_succeeds(distro, rmw, tmp_path, DOMAIN_SPIN, 12, timeout=15, outcome=outcome,
                                  args=["param", "get", "/cdik", "clearance"])


def _every_fresh_process_succeeds(distro, rmw, tmp_path, domain_base, count, timeout, outcome, args):
    """`ros2 <args>` from `count` new processes beside a default-config cdik_node: `outcome(done)` must be "ok"
    for every one (no retry), and the node must stay up."""
    build = ros2.require_ros2(distro)
    ros2.require_cdik("cdik_node")
    domain = domain_base + COMBOS.index((distro, rmw))
    with DefaultCdikNode(domain, tmp_path / "cdik", "startup: {first_pose_wait: 0.0}\n") as node, \
            ros2.Ros2Env(build, rmw, domain, tmp_path / "ros") as env:
        ros2.wait_for_output(node.child, r"loop running", 15)
        outcomes = []
        for _ in range(count):
            started = time.monotonic()
            outcomes.append(outcome(env.ros2(args, timeout=timeout)))
            assert node.child.poll() is None, node_state(node)
            print(f"  {outcomes[-1]} after {time.monotonic() - started:.1f} s")
        assert outcomes.count("ok") == len(outcomes), f"{distro}/{rmw}: {outcomes}\n{node.output()[-3000:]}"


# ------------------------------------------------------------------------ point 0: a Jazzy Fast DDS 2.14 peer

def jazzy_fastrtps_env(tmp_path, domain):
    """Jazzy on rmw_fastrtps_cpp with its DEFAULT transports (no FASTDDS_BUILTIN_TRANSPORTS: shared memory on)."""
    env = ros2.Ros2Env(ros2.require_ros2("jazzy"), "rmw_fastrtps_cpp", domain, tmp_path / "ros")
    assert "FASTDDS_BUILTIN_TRANSPORTS" not in env.env and "FASTRTPS_DEFAULT_PROFILES_FILE" not in env.env
    return env


def _jazzy_fastrtps_beside(env, node):
    """Starts a Jazzy monitor node and `ros2 topic list` (env: jazzy_fastrtps_env) beside the running node, in
    this namespace's one /dev/shm. Returns (monitor, listing)."""
    monitor = env.python(NODES / "cdik_monitor.py", [], name="jazzy_monitor")
    ros2.wait_for_output(monitor, "monitor up: rmw rmw_fastrtps_cpp", 20)
    return monitor, _listing_with_node_topics(env, node)


def _listing_with_node_topics(env, node, timeout=20.0):
    """Fresh `ros2 topic list` processes until one lists the node's own topics (/cdik/joint_command alone could be
    the monitor's subscription), the node exits or `timeout` passes; returns the last listing. Retried because a
    fresh Jazzy rmw_fastrtps participant beside another Jazzy one on this host misses the WHOLE graph (it lists
    only its own /parameter_events and /rosout) in about 3 runs of 10 with --spin-time 1, cdik_node or an rclpy
    talker alike (measured here; 1 in 10 with --spin-time 2)."""
    end = time.monotonic() + timeout
    while True:
        listing = env.ros2(["topic", "list", "--spin-time", "2"], timeout=20)
        if {"/cdik/status", "/arm/target_pose"} <= set(listing.stdout.split()) or time.monotonic() > end \
                or node.child.poll() is not None:
            return listing


def _peer_lists_and_receives(env, node, monitor, listing, label):
    """What a Jazzy peer beside the node must see: the node's topics in its first `ros2 topic list`, commands at
    ~125 Hz with the UR joint names in its monitor node, and, after one more short-lived participant (`ros2 topic
    list` again), the node still running. Returns the monitor's rate (Hz)."""
    assert {"/cdik/status", "/arm/target_pose"} <= set(listing.stdout.split()), \
        f"`ros2 topic list` ({label}):\n{listing.stdout}\n{listing.stderr}\n{node_state(node)}"
    wait_record(monitor, "commands", lambda r: r["count"] > 0, 15,
                f"the {label} node receives commands ({node_state(node)})")
    rate, _, last = command_rate(monitor, 3.0)
    assert RATE_RANGE[0] <= rate <= RATE_RANGE[1], f"{label} node got {rate:.1f} Hz ({node_state(node)})"
    assert last["names"] == UR_JOINTS, last
    again = _listing_with_node_topics(env, node)
    assert "/cdik/status" in again.stdout.split(), f"{again.stdout}\n{again.stderr}\n{node_state(node)}"
    assert node.child.poll() is None, node_state(node)
    return rate


def test_jazzy_fastrtps_beside_the_node(tmp_path):
    ros2.require_ros2("jazzy")
    ros2.require_cdik("cdik_node")
    if ros2.isolation() != "netns":
        pytest.skip("needs a private /dev/shm (run_ros2_pytest.sh): this test puts Fast DDS 2.14 segments there")
    with DefaultCdikNode(DOMAIN_BESIDE, tmp_path / "cdik", "startup: {first_pose_wait: 0.0}\n") as node:
        ros2.wait_for_output(node.child, r"loop running", 15)
        # The default profile is UDP only: the node itself leaves nothing in /dev/shm.
        own = [p.name for p in Path("/dev/shm").iterdir() if "fastrtps" in p.name]
        assert not own, f"cdik_node's default profile opened shared memory: {own}"
        with jazzy_fastrtps_env(tmp_path, DOMAIN_BESIDE) as env:
            monitor, listing = _jazzy_fastrtps_beside(env, node)
            # The Jazzy side really is on shared memory (Fast DDS 2.14's segments and port files are there).
            segments = sorted(p.name for p in Path("/dev/shm").iterdir() if p.name.startswith("fastrtps_"))
            assert any(re.fullmatch(r"fastrtps_port\d+", s) for s in segments), f"no SHM port segment: {segments}"
            rate = _peer_lists_and_receives(env, node, monitor, listing, "Jazzy, fastrtps")
            print(f"\nJazzy rmw_fastrtps_cpp (SHM segments {segments}) beside cdik_node: {rate:.1f} Hz received; "
                  f"ros2 topic list:\n{listing.stdout}")
        output = node.output()
        assert "segment_manager.hpp" not in output and "Assertion" not in output, output
        assert node.stop() == 0, f"cdik_node did not end cleanly:\n{node.output()[-2000:]}"


def test_jazzy_cyclonedds_on_another_host(tmp_path):
    # ROS 2 Jazzy's default RMW on another host (network namespace) than the node: a monitor node and `ros2 topic
    # list`, each a participant whose readers share the SPDP multicast group. Before the node's UDP transport
    # selected unicast locators (ros_dds/src/unicast_udp_transport.hpp) this aborted it within 2 s (Fast DDS 2.9.1,
    # OutputTrafficManager.hpp:87); on one host the same peers aborted it too (the jazzy-cyclonedds cases above).
    ros2.require_ros2("jazzy")
    ros2.require_cdik("cdik_node")
    sys.path.insert(0, str(HERE.parent / "interop"))
    import netns  # tests/interop
    reason = netns.unavailable_reason()
    if reason:
        pytest.skip(reason)
    with netns.TwoHosts(f"c{os.getpid() % 100000}", multicast=True) as hosts:
        with DefaultCdikNode(DOMAIN_ACROSS, tmp_path / "cdik", "startup: {first_pose_wait: 0.0}\n",
                             prefix=hosts.host("node").prefix) as node:
            ros2.wait_for_output(node.child, r"loop running", 15)
            before = hosts.link_bytes()
            with ros2.Ros2Env(ros2.require_ros2("jazzy"), "rmw_cyclonedds_cpp", DOMAIN_ACROSS, tmp_path / "ros",
                              extra_env={"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"},
                              prefix=hosts.host("peer").prefix) as env:
                monitor = env.python(NODES / "cdik_monitor.py", [], name="jazzy_cyclone_monitor")
                ros2.wait_for_output(monitor, "monitor up: rmw rmw_cyclonedds_cpp", 20)
                listing = _listing_with_node_topics(env, node)
                rate = _peer_lists_and_receives(env, node, monitor, listing, "Jazzy, cyclonedds, other host")
            received, sent = (now - then for now, then in zip(hosts.link_bytes(), before))
            # 3 s of 125 Hz commands at least crossed the link (the node sends them nowhere else).
            assert sent > 100_000, f"only {sent} B left the node's host"
            print(f"\nJazzy rmw_cyclonedds_cpp on another host: {rate:.1f} Hz received; {sent} B sent / {received} B "
                  f"received over the link")
            output = node.output()
            assert "Assertion" not in output, output
            assert node.stop() == 0, f"cdik_node did not end cleanly:\n{node.output()[-2000:]}"


@pytest.mark.skipif(os.environ.get("CDIK_ROS2_CRASH_DEMO") != "1",
                    reason="crash demonstration: set CDIK_ROS2_CRASH_DEMO=1 (puts the node on shared memory beside "
                           "a Jazzy Fast DDS 2.14 node and expects Fast DDS 2.9.1 to abort it)")
def test_jazzy_fastrtps_crash_demo(tmp_path):
    # The check above can fail: the same peers, with the node on the shared-memory profile, abort it (Fast DDS 2.9.1
    # meets 2.14's segments; qos/README.md "Transports").
    ros2.require_ros2("jazzy")
    ros2.require_cdik("cdik_node")
    if ros2.isolation() != "netns":
        pytest.skip("needs a private /dev/shm (run_ros2_pytest.sh)")
    with ros2.CdikNode(DOMAIN_CRASH, tmp_path / "cdik", profile="cdik_participant_shm_udp",
                       extra_yaml="startup: {first_pose_wait: 0.0}\n") as node:
        ros2.wait_for_output(node.child, r"loop running", 15)
        with jazzy_fastrtps_env(tmp_path, DOMAIN_CRASH) as env:
            _jazzy_fastrtps_beside(env, node)
            ros2.wait_for(lambda: node.child.poll() is not None, 15, what="the known abort of cdik_node")
        assert node.child.returncode == -signal.SIGABRT, node_state(node)
        assert "segment_manager.hpp" in node.output(), node.output()[-2000:]
        print(f"\nreproduced: {node.output().splitlines()[-1][:200]}")


# --------------------------------------------------------------------------- point 1: ROS 2 defaults drive it

@pytest.mark.parametrize("distro,rmw", COMBOS, ids=IDS)
def test_ros_defaults_drive_the_node(distro, rmw, tmp_path):
    build = ros2.require_ros2(distro)
    ros2.require_cdik("cdik_node")
    install = built_cdik_msgs(build)
    label = f"{distro}/{rmw}"
    domain = DOMAIN_DEFAULTS + COMBOS.index((distro, rmw))
    pose = start_pose(tmp_path)
    pose_args = ["/arm/target_pose", *map(repr, pose)]
    report = []
    # Startup as configured by default: the node waits for the first poses and starts at their collision-free IK.
    with DefaultCdikNode(domain, tmp_path / "cdik") as node, \
            ros2.Ros2Env(build, rmw, domain, tmp_path / "ros", overlays=[install]) as env:
        monitor = env.python(NODES / "cdik_monitor.py", ["--status"], name="monitor")
        operator = env.python(NODES / "pose_publisher.py", [*pose_args, "--qos", "default"], name="default_pub")
        ros2.wait_for_output(operator, f"pose publisher up: rmw {rmw} qos default", 20)
        ros2.wait_for_output(node.child, r"loop running", 20)
        # The first pose is reachable: the node starts at its IK (not at the default posture after first_pose_wait).
        assert "start state from a collision-free IK of the first operator poses" in node.output(), node.output()

        # (1) A default-QoS rclpy publisher drives it; default subscriptions get commands and status.
        tracking = wait_record(monitor, "status", lambda r: r["state"] == TRACKING, 15,
                               f"{label}: TRACKING with a default-QoS publisher ({node_state(node)})")
        # The window starts once commands flow (the share below assumes the loop ran through all of it).
        wait_record(monitor, "commands", lambda r: r["count"] > 0, 5, f"{label}: commands reach a default subscriber")
        time.sleep(0.3)
        rate, window_start, first = command_rate(monitor, 2.5)
        share, near = received_share(monitor, window_start, first)
        assert RATE_RANGE[0] <= rate <= RATE_RANGE[1], f"{label}: default subscriber got {rate:.1f} Hz"
        # Measured 99.4-100 % on all four: 3 % leaves room for a host stall in the 2.5 s window, not for a pattern.
        assert share >= 0.97, f"{label}: the default subscriber got {share:.1%} of the commands written ({near})"
        assert first["names"] == UR_JOINTS, first
        # The pose circles (2 cm, 4 s a turn): over the 2.5 s window the commanded joints must have moved.
        window = [r for r in records(monitor, "commands") if window_start["t"] <= r["t"] <= first["t"]]
        moved = max(abs(a - b) for r in window for a, b in zip(r["position"], window[0]["position"]))
        assert moved > 5e-3, f"{label}: the joint commands follow the moving pose (max change {moved} rad)"
        statuses = [r for r in records(monitor, "status") if r["t"] >= tracking["t"]]
        assert statuses and all(r["state"] == TRACKING for r in statuses[-10:]), statuses[-10:]
        # Nothing monitors a deadline that the publisher did not offer: no misses now, and none after it vanishes.
        assert statuses[-1]["deadline_miss_count"] == 0, statuses[-1]
        report.append(f"default-QoS pub: TRACKING, {rate:.1f} Hz on a default subscriber ({share:.1%} of the "
                      f"commands written; command deadline misses {near[0]['command_deadline_miss_count']} -> "
                      f"{near[1]['command_deadline_miss_count']}), joints moved {moved:.3f} rad")
        operator.send_signal(signal.SIGKILL)  # abruptly: no goodbye on the wire
        operator.wait(5)
        killed_at = time.monotonic()
        held = wait_record(monitor, "status", lambda r: r["t"] > killed_at and r["state"] == HOLDING, 3,
                           f"{label}: the hold watchdog holds once the poses stop")
        time.sleep(0.8)
        quiet = status_now(monitor, time.monotonic(), f"{label}: status after the default publisher vanished")
        assert quiet["deadline_miss_count"] == 0, f"{label}: a deadline nobody offered was counted: {quiet}"
        report.append(f"default-QoS pub killed: {held['hold_reason']!r}, deadline_miss_count stays 0")

        # (2) `ros2 topic pub` (default QoS, header.stamp 0) drives it too.
        x, y, z, qx, qy, qz, qw = pose
        value = (f"{{header: {{frame_id: world}}, pose: {{position: {{x: {x}, y: {y}, z: {z}}}, "
                 f"orientation: {{x: {qx}, y: {qy}, z: {qz}, w: {qw}}}}}}}")
        pub_started = time.monotonic()
        pub = ros2.start_process(["ros2", "topic", "pub", "-r", str(int(LOOP_HZ)), "-p", "100000", "/arm/target_pose",
                                  "geometry_msgs/msg/PoseStamped", value], env.log_dir, "topic_pub", env=env.env)
        try:
            wait_record(monitor, "status", lambda r: r["t"] > pub_started and r["state"] == TRACKING, 15,
                        f"{label}: `ros2 topic pub` drives the node ({pub.output()[-500:]}; {node_state(node)})")
            notice = "a pose stamped 0 (as `ros2 topic pub` sends) is taken as stamped on receipt"
            time.sleep(1.0)
            assert node.output().count(notice) == 1, f"{label}: the zero-stamp notice once:\n{node.output()}"
            rejected = [r for r in records(monitor, "status") if r["t"] > pub_started and
                        "stale" in (r["last_rejection_reason"] or "")]
            assert not rejected, f"{label}: stamp-0 poses refused as stale: {rejected[-1]}"
        finally:
            ros2.stop_process(pub)
        report.append("ros2 topic pub (stamp 0): TRACKING, notice logged once")

        # (3) A publisher offering the 12 ms deadline is deadline-monitored: stopped abruptly, misses are counted.
        deadline_pub = env.python(NODES / "pose_publisher.py", [*pose_args, "--qos", "deadline"], name="deadline_pub")
        ros2.wait_for_output(deadline_pub, f"pose publisher up: rmw {rmw} qos deadline", 20)
        started = time.monotonic()
        wait_record(monitor, "status", lambda r: r["t"] > started and r["state"] == TRACKING, 15,
                    f"{label}: TRACKING with the deadline publisher")
        time.sleep(0.5)
        before = status_now(monitor, time.monotonic(), f"{label}: status before the deadline publisher stops")
        deadline_pub.send_signal(signal.SIGKILL)
        deadline_pub.wait(5)
        killed_at = time.monotonic()
        time.sleep(0.6)
        after = status_now(monitor, time.monotonic(), f"{label}: status after the deadline publisher stopped")
        grown = after["deadline_miss_count"] - before["deadline_miss_count"]
        # 0.6 s without a sample against a 12 ms deadline: dozens of misses, at least a handful on a slow host.
        assert grown >= 5, f"{label}: deadline misses grew by {grown} in {after['t'] - killed_at:.2f} s: " \
                           f"{before} -> {after}"
        report.append(f"deadline pub killed: deadline_miss_count {before['deadline_miss_count']} -> "
                      f"{after['deadline_miss_count']} in {after['t'] - killed_at:.2f} s")
        assert node.child.poll() is None, node_state(node)
    print(f"\n{label}:\n  " + "\n  ".join(report))
