"""cdik_node with DDS Security from the project's keystore (deploy/security/cdik-keystore.sh), against the
project's own Fast DDS tools as the other participants (cdik-operator, cdik-listener), each with an enclave:

- the operator's enclave drives the node; a participant without a certificate discovers nothing of it (its
  listener gets no command) and moves nothing (an unsecured operator streaming poses leaves the commands still);
- the loopback traffic of a secured run never carries the bytes of a pose the operator sent, and a plaintext run
  does (a raw AF_PACKET socket on lo, root only);
- an enclave with a valid certificate but no permission to publish target poses (the observer) cannot create the
  writer; a peer that does not hold itself to its permissions (its governance leaves pose writes unchecked) is
  refused by the node, which logs the refused match, and the commands do not follow it;
- the observer reads cdik's parameters but its set_parameters is refused; the supervisor's is accepted;
- an expired certificate, one of another CA, a missing enclave: the node exits 2 naming the file and the reason,
  before any DDS participant exists.
Domains 218..219 (the interop suite's range) and 160..161.
"""
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import threading
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "interop"))
import scenario  # noqa: E402
from scenario import Host, Processes  # noqa: E402

SOURCE_DIR = Path(os.environ.get("CDIK_SOURCE_DIR", Path(__file__).resolve().parents[2]))
KEYSTORE_SH = SOURCE_DIR / "deploy" / "security" / "cdik-keystore.sh"
DOMAIN = 218
CAPTURE_DOMAIN = 219
PERMISSION_DOMAIN = 160
PARAMETER_DOMAIN = 161
PARAM = os.environ.get("CDIK_PARAM_EXE", "")


@pytest.fixture(scope="module")
def keystore(tmp_path_factory):
    scenario.require_executables()
    root = tmp_path_factory.mktemp("keys")
    keys = root / "keystore"
    subprocess.run(["bash", KEYSTORE_SH, "create", keys], check=True, capture_output=True)
    other = root / "other_keystore"
    subprocess.run(["bash", KEYSTORE_SH, "create", other], check=True, capture_output=True)
    for args in (["/expired", "--backdate", "10", "--days", "5"], ["/rogue", "--signed-by", other]):
        subprocess.run(["bash", KEYSTORE_SH, "add-enclave", keys, *map(str, args)], check=True, capture_output=True)
    return keys


def unchecked_pose_writes_enclave(keys, base="/observer", name="/observer_unchecked"):
    """An enclave with `base`'s certificate and permissions and a governance, signed by the keystore's CA, that does
    not control who writes target poses: its own Fast DDS then creates the pose writer its permissions deny, as a
    peer would that does not enforce its side (a modified or foreign stack). Only the node's own check remains."""
    source, enclave = keys / "enclaves" / base.strip("/"), keys / "enclaves" / name.strip("/")
    enclave.mkdir(exist_ok=True)
    for name_ in ("cert.pem", "key.pem", "identity_ca.cert.pem", "permissions_ca.cert.pem", "permissions.p7s"):
        shutil.copyfile(source / name_, enclave / name_)
    governance = (keys / "enclaves" / "governance.xml").read_text()
    rule_start = governance.index("<topic_expression>rt/*/target_pose</topic_expression>")
    rule_end = governance.index("</topic_rule>", rule_start)
    rule = governance[rule_start:rule_end].replace(
        "<enable_write_access_control>true</enable_write_access_control>",
        "<enable_write_access_control>false</enable_write_access_control>")
    assert "<enable_write_access_control>false" in rule
    lax = enclave / "governance.xml"
    lax.write_text(governance[:rule_start] + rule + governance[rule_end:])
    subprocess.run(["openssl", "smime", "-sign", "-text", "-in", lax, "-out", enclave / "governance.p7s",
                    "-signer", keys / "public" / "permissions_ca.cert.pem",
                    "-inkey", keys / "private" / "permissions_ca.key.pem"], check=True, capture_output=True)
    return name


def node_config(directory, domain, keys, enclave="/cdik"):
    path = directory / f"cdik{enclave.replace('/', '_')}.yaml"
    security = f"security: {{enabled: true, keystore: {keys}, enclave: {enclave}}}\n" if keys else ""
    path.write_text(f"dds: {{domain_id: {domain}}}\n{security}startup: {{first_pose_wait: 0}}\n")
    return path


def tool_security(keys, enclave):
    return ["--keystore", keys, "--enclave", enclave] if keys else []


def listen(procs, name, domain, keys, enclave, seconds, wait_first):
    summary = procs.directory / f"{name}.json"
    return procs.start(name, [scenario.LISTENER, "--domain", domain, "--duration", seconds, "--wait-first", wait_first,
                              "--summary-json", summary, *tool_security(keys, enclave)], Host()), summary


def read(summary):
    return json.loads(summary.read_text()) if summary.exists() else {}


def test_only_authenticated_participants_see_or_move_the_node(tmp_path, keystore):
    procs = Processes(tmp_path)
    try:
        node = procs.start("node", [scenario.NODE, "--config", node_config(tmp_path, DOMAIN, keystore)], Host())
        scenario.wait_for(lambda: "running; SIGINT or SIGTERM stops" in node.output(), 60, "the secured node", [node])
        assert "DDS security: enclave /cdik" in node.output(), node.output()
        # No certificate: an operator streaming poses and a listener. Then the observer enclave listens.
        intruder = procs.start("intruder", [scenario.OPERATOR, "--domain", DOMAIN, "--duration", "4"], Host())
        outsider, outsider_summary = listen(procs, "outsider", DOMAIN, None, None, 2, 6)
        observer, observer_summary = listen(procs, "observer", DOMAIN, keystore, "/observer", 2, 20)
        assert observer.wait(60) == 0, observer.output()
        outsider.wait(60)
        intruder.wait(60)
        still = read(observer_summary)
        assert still.get("commands", 0) > 100, f"the observer enclave got no commands: {still}\n{observer.output()}"
        assert still["max_velocity"] == 0.0, f"an unauthenticated operator moved the arm: {still}"
        assert read(outsider_summary).get("commands", 0) == 0, "a participant without a certificate got commands"
        # The operator's enclave drives it.
        operator = procs.start("operator", [scenario.OPERATOR, "--domain", DOMAIN, "--duration", "4",
                                            *tool_security(keystore, "/operator")], Host())
        moving, moving_summary = listen(procs, "moving", DOMAIN, keystore, "/observer", 2.5, 20)
        assert moving.wait(60) == 0, moving.output()
        assert operator.wait(60) == 0, operator.output()
        followed = read(moving_summary)
        assert followed["max_velocity"] > 1e-3 and "TRACKING" in followed["states"], followed
        print(f"secured: observer got {still['commands']} still commands with the intruder streaming, "
              f"{followed['commands']} moving ones with the operator enclave; the outsider got none")
    finally:
        procs.stop_all()


def test_an_enclave_without_the_pose_permission_is_refused(tmp_path, keystore):
    procs = Processes(tmp_path)
    unchecked = unchecked_pose_writes_enclave(keystore)
    try:
        node = procs.start("node", [scenario.NODE, "--config", node_config(tmp_path, PERMISSION_DOMAIN, keystore)],
                           Host())
        scenario.wait_for(lambda: "running; SIGINT or SIGTERM stops" in node.output(), 60, "the secured node", [node])
        # The observer's own Fast DDS refuses it the pose writer: the operator tool stops and says so.
        observer_operator = procs.start("observer_operator", [
            scenario.OPERATOR, "--domain", PERMISSION_DOMAIN, "--duration", "2",
            *tool_security(keystore, "/observer")], Host())
        assert observer_operator.wait(60) != 0, observer_operator.output()
        assert "rt/arm/target_pose" in observer_operator.output(), observer_operator.output()
        # A peer that creates the writer anyway: the node refuses the match, logs it, and the arm stays still.
        intruder = procs.start("unchecked_operator", [
            scenario.OPERATOR, "--domain", PERMISSION_DOMAIN, "--duration", "5",
            *tool_security(keystore, unchecked)], Host())
        listener, summary = listen(procs, "listener", PERMISSION_DOMAIN, keystore, "/observer", 2.5, 20)
        assert listener.wait(60) == 0, listener.output()
        intruder.wait(60)
        still = read(summary)
        assert still.get("commands", 0) > 100, f"the observer got no commands: {still}"
        assert still["max_velocity"] == 0.0, f"a peer without the pose permission moved the arm: {still}"
        refused = [line for line in node.output().splitlines()
                   if "DDS security refused" in line and "rt/arm/target_pose" in line]
        assert refused, f"the node did not log the refused pose writer:\n{node.output()}"
        print(f"observer's operator: {observer_operator.output().strip().splitlines()[-1]}\n"
              f"node log: {refused[0]}\nlistener: {still['commands']} commands, max |qd| {still['max_velocity']}")
    finally:
        procs.stop_all()


def param(keys, enclave, *arguments):
    result = subprocess.run([PARAM, "--domain", str(PARAMETER_DOMAIN), "--timeout", "20",
                             *(tool_security(keys, enclave) if keys else []), *arguments],
                            capture_output=True, text=True, timeout=90)
    return result.returncode, result.stdout + result.stderr


@pytest.mark.skipif(not PARAM, reason="CDIK_PARAM_EXE not given (run through ctest)")
def test_only_the_supervisor_sets_parameters(tmp_path, keystore):
    procs = Processes(tmp_path)
    try:
        node = procs.start("node", [scenario.NODE, "--config", node_config(tmp_path, PARAMETER_DOMAIN, keystore)],
                           Host())
        scenario.wait_for(lambda: "running; SIGINT or SIGTERM stops" in node.output(), 60, "the secured node", [node])
        code, before = param(keystore, "/observer", "get", "clearance")
        assert code == 0, before
        code, refused = param(keystore, "/observer", "set", "clearance", "0.021")
        assert code == 4 and "set_parameters" in refused and "/observer" in refused, refused
        code, accepted = param(keystore, "/supervisor", "set", "clearance", "0.021")
        assert code == 0, accepted
        code, after = param(keystore, "/observer", "get", "clearance")
        assert code == 0 and "0.021" in after, after
        code, outsider = param(None, None, "get", "clearance")
        assert code == 2, f"a participant without a certificate read the parameters: {outsider}"
        print(f"observer get: {before.strip()}; observer set refused: {refused.strip().splitlines()[-1]}; "
              f"supervisor set: {accepted.strip()}; then {after.strip()}; no certificate: exit {code}")
    finally:
        procs.stop_all()


class LoopbackCapture:
    """UDP payloads on lo to the RTPS ports of one domain while it runs (AF_PACKET: needs root). Only that domain's
    ports (7400 + 250 domain and its 250 successors, RTPS's default mapping): the tests running beside this one
    send the same circumnavigation in plaintext on their own domains."""

    def __init__(self, domain):
        self.ports = range(7400 + 250 * domain, 7400 + 250 * (domain + 1))
        self.socket = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
        self.socket.bind(("lo", 0))
        self.socket.settimeout(0.2)
        self.payloads = []
        self.running = True
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while self.running:
            try:
                frame = self.socket.recv(65535)
            except socket.timeout:
                continue
            if len(frame) > 42 and frame[12:14] == b"\x08\x00" and frame[23] == 17:  # IPv4, UDP
                udp = 14 + (frame[14] & 0x0F) * 4
                if struct.unpack(">H", frame[udp + 2:udp + 4])[0] in self.ports:
                    self.payloads.append(frame[udp + 8:])

    def stop(self):
        self.running = False
        self.thread.join()
        self.socket.close()
        return b"".join(self.payloads)


def pose_patterns(directory):
    """The 24 bytes (x, y, z little-endian doubles) of every pose cdik-operator sends (its circumnavigation)."""
    trajectory = directory / "circumnavigation.csv"
    subprocess.run([scenario.CIRCUMNAVIGATION, "--out", trajectory], check=True, capture_output=True)
    rows = [line.split(",") for line in trajectory.read_text().splitlines()[1:] if line]
    return {struct.pack("<3d", float(r[2]), float(r[3]), float(r[4])) for r in rows[:600]}


def run_captured(directory, keys):
    procs = Processes(directory)
    capture = LoopbackCapture(CAPTURE_DOMAIN)
    try:
        config = node_config(directory, CAPTURE_DOMAIN, keys)
        node = procs.start("node", [scenario.NODE, "--config", config], Host())
        scenario.wait_for(lambda: "running; SIGINT or SIGTERM stops" in node.output(), 60, "the node", [node])
        operator = procs.start("operator", [scenario.OPERATOR, "--domain", CAPTURE_DOMAIN, "--duration", "2",
                                            "--trajectory", directory / "circumnavigation.csv",
                                            *tool_security(keys, "/operator")], Host())
        assert operator.wait(60) == 0, operator.output()
    finally:
        procs.stop_all()
    return capture.stop()


@pytest.mark.skipif(os.geteuid() != 0, reason="capturing loopback traffic needs root (AF_PACKET)")
def test_no_plaintext_pose_on_the_wire_when_secured(tmp_path, keystore):
    patterns = pose_patterns(tmp_path)
    plain = run_captured(tmp_path, None)
    seen_plain = sum(1 for p in patterns if p in plain)
    secured = run_captured(tmp_path, keystore)
    seen_secured = sum(1 for p in patterns if p in secured)
    print(f"poses found on lo: plaintext run {seen_plain} of {len(patterns)} ({len(plain)} bytes captured), "
          f"secured run {seen_secured} ({len(secured)} bytes)")
    assert seen_plain > 50, "the capture does not see the plaintext poses: it cannot judge the secured run"
    assert len(secured) > 100_000 and seen_secured == 0


@pytest.mark.parametrize("enclave, reason", [("/expired", "the certificate has expired"),
                                             ("/rogue", "not issued by"),
                                             ("/nobody", "missing")])
def test_an_unusable_enclave_stops_the_node_with_the_reason(tmp_path, keystore, enclave, reason):
    config = node_config(tmp_path, DOMAIN, keystore, enclave)
    result = subprocess.run([scenario.NODE, "--config", config], capture_output=True, text=True, timeout=60)
    output = result.stdout + result.stderr
    assert result.returncode == 2, output
    assert reason in output and "security:" in output, output
    assert "DDS participant" not in output, f"a participant was created before the check:\n{output}"
