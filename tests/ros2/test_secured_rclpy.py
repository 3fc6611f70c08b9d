"""The secured cdik_node (DDS Security from deploy/security/cdik-keystore.sh) against real ROS 2 nodes that use the
same keystore the way ROS 2 does (ROS_SECURITY_ENABLE, ROS_SECURITY_STRATEGY=Enforce, ROS_SECURITY_KEYSTORE,
ROS_SECURITY_ENCLAVE_OVERRIDE): rclpy nodes and the `ros2` CLI, each in its enclave.

- /operator: an rclpy pose publisher drives the node (TRACKING; its commands reach an rclpy subscriber in /observer);
- /observer: reads commands, status and parameters; rcl cannot create its pose publisher, and its `ros2 param set`
  is refused while /supervisor's is adopted;
- no enclave (plain ROS 2): `ros2 param get` does not find the node at all.
The case: Humble on rmw_fastrtps_cpp (Debian's Fast DDS 2.9.1, as cdik). Not cases, measured once:
- rmw_cyclonedds_cpp (Debian's Cyclone DDS 0.10.2, Humble and Jazzy): Cyclone reads the keystore (its parser needs
  domain bounds <= 230, the keystore's default since) and an rclpy /observer on it gets cdik's status, but the
  handshake fails whenever the Fast DDS side begins it (Cyclone: "Begin handshake reply failed: Failed to convert
  octet sequence to ASN1 integer"; the /operator's pose stream never arrives): Fast DDS 2.9 encodes its DH public
  key as Cyclone does not read it (eclipse-cyclonedds/cyclonedds#701, #1547, eProsima/Fast-DDS#3259).
- Jazzy's rmw_fastrtps_cpp: the tree's Fast DDS 2.14.6 is built with SECURITY off (its README).
"""
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import ros2_support as ros2  # noqa: E402
from test_cdik_cli import (NODES, SPINS, TRACKING, UR_JOINTS, Cli, DefaultCdikNode, built_cdik_msgs,  # noqa: E402
                           command_rate, node_state, records, start_pose, wait_record)

KEYSTORE_SH = ros2.REPO_DIR / "deploy" / "security" / "cdik-keystore.sh"
CASES = [("humble", "rmw_fastrtps_cpp")]
IDS = [f"{d}-{r.split('_')[1]}" for d, r in CASES]
DOMAIN_BASE = 125  # test_cdik_cli.py's cases use 100..124


def secured_env(build, rmw, domain, log_dir, overlay, keystore, enclave):
    return ros2.Ros2Env(build, rmw, domain, log_dir, overlays=[overlay], extra_env={
        "ROS_SECURITY_ENABLE": "true", "ROS_SECURITY_STRATEGY": "Enforce", "ROS_SECURITY_KEYSTORE": str(keystore),
        "ROS_SECURITY_ENCLAVE_OVERRIDE": enclave})


@pytest.mark.parametrize("distro,rmw", CASES, ids=IDS)
def test_secured_ros2_nodes_drive_read_and_configure_the_node(distro, rmw, tmp_path):
    build = ros2.require_ros2(distro)
    ros2.require_cdik("cdik_node")
    install = built_cdik_msgs(build)
    label = f"{distro}/{rmw} secured"
    domain = DOMAIN_BASE + CASES.index((distro, rmw))
    keystore = tmp_path / "keystore"
    subprocess.run(["bash", KEYSTORE_SH, "create", keystore], check=True, capture_output=True, timeout=120)
    pose = start_pose(tmp_path)
    security = f"security: {{enabled: true, keystore: {keystore}, enclave: /cdik}}\n"
    report = []
    with DefaultCdikNode(domain, tmp_path / "cdik", extra_yaml=security) as node, \
            secured_env(build, rmw, domain, tmp_path / "operator", install, keystore, "/operator") as operator_env, \
            secured_env(build, rmw, domain, tmp_path / "observer", install, keystore, "/observer") as observer_env, \
            secured_env(build, rmw, domain, tmp_path / "supervisor", install, keystore, "/supervisor") as supervisor, \
            ros2.Ros2Env(build, rmw, domain, tmp_path / "plain", overlays=[install]) as plain_env:
        ros2.wait_for_output(node.child, r"DDS security: enclave /cdik", 20)
        monitor = observer_env.python(NODES / "cdik_monitor.py", ["--status"], name="observer_monitor")
        operator = operator_env.python(NODES / "pose_publisher.py", ["/arm/target_pose", *map(repr, pose)],
                                       name="operator")
        ros2.wait_for_output(operator, f"pose publisher up: rmw {rmw}", 30)
        tracking = wait_record(monitor, "status", lambda r: r["state"] == TRACKING, 30,
                               f"{label}: TRACKING on the /operator enclave's poses ({node_state(node)})")
        wait_record(monitor, "commands", lambda r: r["count"] > 0, 10, f"{label}: commands reach /observer")
        rate, window_start, last = command_rate(monitor, 2.0)
        window = [r for r in records(monitor, "commands") if window_start["t"] <= r["t"] <= last["t"]]
        moved = max(abs(a - b) for r in window for a, b in zip(r["position"], window[0]["position"]))
        assert last["names"] == UR_JOINTS, last
        assert 100.0 <= rate <= 140.0 and moved > 5e-3, f"{label}: {rate:.1f} Hz, joints moved {moved} rad"
        report.append(f"/operator rclpy drives it: TRACKING at t={tracking['t']:.1f}, /observer rclpy gets "
                      f"{rate:.1f} Hz, joints moved {moved:.3f} rad")

        # The observer's rcl cannot create a pose writer: its permissions do not grant rt/arm/target_pose.
        intruder = observer_env.python(NODES / "pose_publisher.py", ["/arm/target_pose", *map(repr, pose)],
                                       name="observer_operator")
        assert intruder.wait(30) != 0, intruder.output()
        refusal = next((line for line in intruder.output().splitlines() if "RCLError" in line), "")
        assert refusal, f"{label}: the observer's pose publisher was not refused:\n{intruder.output()}"
        report.append(f"/observer pose publisher: {refusal.strip()[:160]}")

        observer_cli = Cli(observer_env, node, label, SPINS[(distro, rmw)])
        supervisor_cli = Cli(supervisor, node, label, SPINS[(distro, rmw)])
        before = observer_cli.run(["param", "get", "/cdik", "clearance"], lambda t: "Double value is" in t,
                                  "/observer reads the clearance", 40)
        refused = observer_cli.run(["param", "set", "/cdik", "clearance", "0.021"],
                                   lambda t: "failed to create client" in t and "Set parameter successful" not in t,
                                   "/observer's set is refused", 40)
        accepted = supervisor_cli.run(["param", "set", "/cdik", "clearance", "0.021"],
                                      lambda t: "Set parameter successful" in t, "/supervisor's set is adopted", 40)
        after = observer_cli.run(["param", "get", "/cdik", "clearance"], lambda t: "Double value is: 0.021" in t,
                                 "/observer reads the supervisor's clearance", 20)
        report.append(f"/observer param get: {before.strip().splitlines()[0]}; /observer param set: "
                      f"{refused.strip().splitlines()[-1][:160]}; /supervisor param set: "
                      f"{accepted.strip().splitlines()[0]}; then {after.strip().splitlines()[0]}")

        # Plain ROS 2 (no enclave) does not find the node: discovery itself is protected.
        outsider = plain_env.ros2(["param", "get", "/cdik", "clearance", "--spin-time", "3"], timeout=30)
        outsider_text = outsider.stdout + outsider.stderr
        assert "Node not found" in outsider_text, f"{label}: plain ROS 2 reached the node:\n{outsider_text}"
        report.append(f"plain ros2 param get: {outsider_text.strip().splitlines()[0]}")
        operator.send_signal(signal.SIGINT)
        assert node.child.poll() is None, node_state(node)
    print(f"{label}:\n  " + "\n  ".join(report))
