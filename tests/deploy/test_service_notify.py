#!/usr/bin/env python3
"""cdik_node's side of systemd's notify protocol (deploy/systemd/cdik.service: Type=notify, WatchdogSec).

The node runs under a fake NOTIFY_SOCKET (a unix datagram socket this test binds) with WATCHDOG_USEC=400000, on DDS
domain 175 (no other test uses it; 233 is beyond 232, where the RTPS ports pass 65535: the node refuses it).
Asserts: --check-config sends nothing; READY=1 arrives once the loop runs and before any WATCHDOG=1; WATCHDOG=1
keeps arriving while the loop cycles, at least every interval / 2; SIGTERM gives STOPPING=1, then exit 0, and no
WATCHDOG=1 after STOPPING=1.
    test_service_notify.py <cdik_node>
"""
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

WATCHDOG_USEC = 400_000
RUN_S = 3.0


def receive_until(sock, deadline, messages, stop_when=None):
    while time.monotonic() < deadline:
        sock.settimeout(max(0.01, deadline - time.monotonic()))
        try:
            data = sock.recv(4096)
        except socket.timeout:
            continue
        for line in data.decode().split("\n"):
            if line:
                messages.append((time.monotonic(), line))
                if stop_when is not None and line == stop_when:
                    return True
    return False


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    node_exe = sys.argv[1]
    if not os.access(node_exe, os.X_OK):
        print(f"SKIP: {node_exe} not built")
        return 77
    with tempfile.TemporaryDirectory() as work:
        config = os.path.join(work, "cdik.yaml")
        with open(config, "w") as out:
            # No operator: start at once from the default posture.
            out.write("dds: {domain_id: 175}\nstartup: {first_pose_wait: 0}\nlogging: {level: info}\n")
        socket_path = os.path.join(work, "notify")
        sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        sock.bind(socket_path)
        env = dict(os.environ, NOTIFY_SOCKET=socket_path, WATCHDOG_USEC=str(WATCHDOG_USEC))
        env.pop("WATCHDOG_PID", None)

        check = subprocess.run([node_exe, "--config", config, "--check-config"], env=env, capture_output=True,
                               text=True, timeout=60)
        assert check.returncode == 0, check.stderr
        early = []
        receive_until(sock, time.monotonic() + 0.2, early)
        assert not early, f"--check-config notified systemd: {early}"
        print("ok: --check-config sends nothing")

        log_path = os.path.join(work, "node.log")
        with open(log_path, "w") as log:
            node = subprocess.Popen([node_exe, "--config", config], env=env, stdout=log, stderr=subprocess.STDOUT)
        messages = []
        try:
            ready = receive_until(sock, time.monotonic() + 40.0, messages, stop_when="READY=1")
            assert ready, f"no READY=1 within 40 s: {messages}"
            assert not any(m == "WATCHDOG=1" for _, m in messages), f"WATCHDOG=1 before READY=1: {messages}"
            ready_at = messages[-1][0]
            print(f"ok: READY=1 ({[m for _, m in messages]})")

            receive_until(sock, time.monotonic() + RUN_S, messages)
            beats = [t for t, m in messages if m == "WATCHDOG=1"]
            assert len(beats) >= int(RUN_S / (WATCHDOG_USEC * 1e-6 / 2)), f"{len(beats)} WATCHDOG=1 in {RUN_S} s"
            gaps = [b - a for a, b in zip([ready_at] + beats, beats)]
            assert max(gaps) < WATCHDOG_USEC * 1e-6 / 2 + 0.1, f"longest gap between WATCHDOG=1: {max(gaps):.3f} s"
            print(f"ok: {len(beats)} WATCHDOG=1 in {RUN_S} s, longest gap {max(gaps) * 1e3:.0f} ms")
            assert node.poll() is None, "the node exited"

            node.send_signal(signal.SIGTERM)
            stopping = receive_until(sock, time.monotonic() + 10.0, messages, stop_when="STOPPING=1")
            assert stopping, f"no STOPPING=1 after SIGTERM: {messages[-5:]}"
            stopping_at = messages[-1][0]
            assert node.wait(timeout=20) == 0, f"exit code {node.returncode}"
            receive_until(sock, time.monotonic() + 0.2, messages)
            late = [m for t, m in messages if t > stopping_at and m == "WATCHDOG=1"]
            assert not late, "WATCHDOG=1 after STOPPING=1"
            print("ok: STOPPING=1 on SIGTERM, exit 0")
        except BaseException:
            if node.poll() is None:
                node.kill()
                node.wait()
            with open(log_path) as log:
                sys.stderr.write(log.read()[-4000:])
            raise
    return 0


if __name__ == "__main__":
    sys.exit(main())
