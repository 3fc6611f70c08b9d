"""The DDS Security keystore of deploy/security/cdik-keystore.sh (issue 14, points 1 and 2).

It checks what a Fast DDS 2.9.1 participant needs from an SROS2-layout keystore: the files where rmw_fastrtps
looks for them, certificates that chain to the CA, S/MIME signatures that verify, XML valid against Fast DDS
2.9.1's XSDs, and grants that fit teleoperation (evaluated here as Fast DDS does: the rules of the grant in order,
topic expressions as fnmatch patterns, then the default). Last, Fast DDS itself loads each enclave: the
fast-discovery-server tool (Debian's fastdds-tools) creates a secured participant from an XML profile, which
validates the identity, the governance and the permissions, and refuses an expired or a wrong-CA certificate.
"""

import fnmatch
import hashlib
import os
import pathlib
import random
import shutil
import socket
import subprocess
import time
import xml.etree.ElementTree as ET

import pytest

SOURCE = pathlib.Path(os.environ.get("CDIK_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SCRIPT = SOURCE / "deploy" / "security" / "cdik-keystore.sh"
ENCLAVES = ["/cdik", "/operator", "/supervisor", "/observer", "/perception"]
ENCLAVE_FILES = ["cert.pem", "key.pem", "identity_ca.cert.pem", "permissions_ca.cert.pem",
                 "governance.p7s", "permissions.p7s"]
PARAM_SERVICES = ["list_parameters", "set_parameters", "get_parameters", "get_parameter_types",
                  "describe_parameters", "set_parameters_atomically"]
WRITE_SERVICES = ["set_parameters", "set_parameters_atomically"]


def run(*args, check=True):
    proc = subprocess.run(["bash", str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=120)
    if check and proc.returncode != 0:
        raise AssertionError(f"{SCRIPT.name} {' '.join(map(str, args))} failed ({proc.returncode}):\n"
                             f"{proc.stdout}{proc.stderr}")
    return proc


def openssl(*args):
    return subprocess.run(["openssl", *map(str, args)], capture_output=True, text=True, timeout=60)


def xsd_dir():
    shared = os.environ.get("CDIK_SHARED_DIR", "")
    d = pathlib.Path(shared) / "data" / "fastdds-2.9.1-xsd"
    if not shared or not (d / "governance.xsd").is_file():
        pytest.skip(f"no Fast DDS 2.9.1 XSDs at {d} (CDIK_SHARED_DIR)")
    if shutil.which("xmllint") is None:
        pytest.skip("xmllint not installed")
    return d


@pytest.fixture(scope="module")
def keystore(tmp_path_factory):
    ks = tmp_path_factory.mktemp("keystore") / "ks"
    run("create", ks)
    return ks


@pytest.fixture(scope="module")
def bad_keystore(tmp_path_factory):
    """A keystore with an expired identity and one signed by another CA (kept apart from `keystore`)."""
    root = tmp_path_factory.mktemp("bad")
    ks, other = root / "ks", root / "other"
    run("create", ks, "--days", "30")
    run("create", other, "--days", "30")
    run("add-enclave", ks, "/expired", "--backdate", "10", "--days", "5")
    run("add-enclave", ks, "/wrong_ca", "--signed-by", other)
    return ks


def enclave_dir(ks, name):
    return ks / "enclaves" / name.lstrip("/")


def signed_content(p7s, ca):
    proc = openssl("smime", "-verify", "-text", "-in", p7s, "-CAfile", ca, "-purpose", "any")
    assert proc.returncode == 0, f"{p7s}: S/MIME signature does not verify against {ca}: {proc.stderr}"
    return proc.stdout.replace("\r\n", "\n")


def tree_hashes(ks):
    return {str(p.relative_to(ks)): (os.readlink(p) if p.is_symlink() else hashlib.sha256(p.read_bytes()).hexdigest())
            for p in sorted(ks.rglob("*")) if p.is_file() or p.is_symlink()}


# ---- point 1: layout, certificates, signatures, schemas ---------------------------------------------------------

def test_layout_is_sros2s(keystore):
    for f in ["public/ca.cert.pem", "public/identity_ca.cert.pem", "public/permissions_ca.cert.pem",
              "private/ca.key.pem", "private/identity_ca.key.pem", "private/permissions_ca.key.pem",
              "enclaves/governance.xml", "enclaves/governance.p7s"]:
        assert (keystore / f).is_file(), f"{keystore / f}: missing"
    # One CA for identity and permissions, by symlink, as `ros2 security create_keystore` does.
    for f in ["public/identity_ca.cert.pem", "public/permissions_ca.cert.pem"]:
        assert os.readlink(keystore / f) == "ca.cert.pem"
    for name in ENCLAVES:
        d = enclave_dir(keystore, name)
        for f in ENCLAVE_FILES:
            assert (d / f).is_file(), f"{d / f}: missing"
        # Relative links, so the keystore can be moved or mounted elsewhere.
        assert os.readlink(d / "governance.p7s") == "../governance.p7s"
        assert os.readlink(d / "identity_ca.cert.pem") == "../../public/identity_ca.cert.pem"
        assert (d / "key.pem").stat().st_mode & 0o077 == 0, f"{d / 'key.pem'}: readable by others"
    assert (keystore / "private" / "ca.key.pem").stat().st_mode & 0o077 == 0


def test_certificates_chain_to_the_ca(keystore):
    ca = keystore / "public" / "ca.cert.pem"
    text = openssl("x509", "-in", ca, "-noout", "-text").stdout
    assert "CA:TRUE" in text and "prime256v1" in text and "ecdsa-with-SHA256" in text
    for name in ENCLAVES:
        d = enclave_dir(keystore, name)
        proc = openssl("verify", "-CAfile", d / "identity_ca.cert.pem", d / "cert.pem")
        assert proc.returncode == 0, f"{d / 'cert.pem'}: {proc.stdout}{proc.stderr}"
        subject = openssl("x509", "-in", d / "cert.pem", "-noout", "-subject", "-nameopt", "RFC2253").stdout
        assert subject.strip() == f"subject=CN={name}"
        text = openssl("x509", "-in", d / "cert.pem", "-noout", "-text").stdout
        assert "prime256v1" in text and "CA:FALSE" in text
        pub_cert = openssl("x509", "-in", d / "cert.pem", "-noout", "-pubkey").stdout
        pub_key = openssl("pkey", "-in", d / "key.pem", "-pubout").stdout
        assert pub_cert == pub_key, f"{d / 'key.pem'}: not the key of cert.pem"


def test_signatures_verify_and_match_the_xml(keystore):
    ca = keystore / "public" / "permissions_ca.cert.pem"
    gov = keystore / "enclaves" / "governance.p7s"
    head = gov.read_text()[:200]
    assert "multipart/signed" in head and "application/x-pkcs7-signature" in head  # S/MIME, as SROS2's
    assert signed_content(gov, ca) == (keystore / "enclaves" / "governance.xml").read_text()
    for name in ENCLAVES:
        d = enclave_dir(keystore, name)
        assert signed_content(d / "permissions.p7s", d / "permissions_ca.cert.pem") == \
            (d / "permissions.xml").read_text()


def test_xml_validates_against_fastdds_2_9_1_xsd(keystore):
    xsd = xsd_dir()
    ca = keystore / "public" / "permissions_ca.cert.pem"
    docs = [("governance", signed_content(keystore / "enclaves" / "governance.p7s", ca))]
    docs += [("permissions", signed_content(enclave_dir(keystore, n) / "permissions.p7s", ca)) for n in ENCLAVES]
    for kind, content in docs:
        proc = subprocess.run(["xmllint", "--noout", "--schema", str(xsd / f"{kind}.xsd"), "-"],
                              input=content, capture_output=True, text=True, timeout=60)
        assert proc.returncode == 0, f"{kind}: {proc.stderr}"


def test_bench_role_measures_the_secured_floor(keystore, tmp_path):
    """cdik-latency-bench's enclave (add-enclave /bench): the operator's grants and the ping-pong topics, which the
    governance protects as it protects poses, so the floor pays the node path's crypto."""
    ks = tmp_path / "ks"
    shutil.copytree(keystore, ks, symlinks=True)
    run("add-enclave", ks, "/bench")
    content = signed_content(enclave_dir(ks, "/bench") / "permissions.p7s", ks / "public" / "permissions_ca.cert.pem")
    proc = subprocess.run(["xmllint", "--noout", "--schema", str(xsd_dir() / "permissions.xsd"), "-"],
                          input=content, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    for topic in ["rt/cdik_bench/ping", "rt/cdik_bench/pong"]:
        assert may(ks, "/bench", "publish", topic) and may(ks, "/bench", "subscribe", topic)
        assert not may(ks, "/operator", "publish", topic)
        assert governance_rule(ks, topic)[1].findtext("data_protection_kind") == \
            governance_rule(ks, "rt/arm/target_pose")[1].findtext("data_protection_kind")
    assert may(ks, "/bench", "publish", "rt/arm/target_pose")
    assert not may(ks, "/bench", "publish", "rq/cdik/set_parametersRequest")


def test_check_subcommand_accepts_a_good_keystore(keystore):
    proc = run("check", keystore)
    assert "OK (5 enclaves)" in proc.stdout


def test_create_again_changes_nothing_and_force_renews(keystore, tmp_path):
    before = tree_hashes(keystore)
    run("create", keystore)
    assert tree_hashes(keystore) == before, "re-running create changed the keystore"
    copy = tmp_path / "ks"
    shutil.copytree(keystore, copy, symlinks=True)
    run("create", copy, "--force")
    after = tree_hashes(copy)
    assert after["public/ca.cert.pem"] != before["public/ca.cert.pem"]
    assert after["enclaves/operator/cert.pem"] != before["enclaves/operator/cert.pem"]
    run("check", copy)


def test_expired_and_wrong_ca_identities(bad_keystore):
    ks = bad_keystore
    expired = enclave_dir(ks, "/expired") / "cert.pem"
    proc = openssl("verify", "-CAfile", ks / "public" / "ca.cert.pem", expired)
    assert proc.returncode != 0 and "certificate has expired" in proc.stdout + proc.stderr
    wrong = enclave_dir(ks, "/wrong_ca") / "cert.pem"
    proc = openssl("verify", "-CAfile", ks / "public" / "ca.cert.pem", wrong)
    assert proc.returncode != 0 and "unable to get local issuer certificate" in proc.stdout + proc.stderr
    # Their permissions are still this keystore's: only the identity is wrong.
    signed_content(enclave_dir(ks, "/wrong_ca") / "permissions.p7s", ks / "public" / "ca.cert.pem")
    proc = run("check", ks, check=False)
    assert proc.returncode != 0
    assert f"{expired}: does not verify" in proc.stderr and "expired" in proc.stderr
    assert f"{wrong}: does not verify" in proc.stderr
    run("check", ks, "/cdik", "/operator")  # the good enclaves of the same keystore pass


def test_errors_name_the_reason(tmp_path):
    proc = run("create", tmp_path / "ks", "--protection", "bogus", check=False)
    assert proc.returncode != 0 and "protection 'bogus'" in proc.stderr
    proc = run("add-enclave", tmp_path / "none", "/x", check=False)
    assert proc.returncode != 0 and "not a keystore" in proc.stderr
    run("create", tmp_path / "ks2", "--days", "2")
    proc = run("add-enclave", tmp_path / "ks2", "bad name", check=False)
    assert proc.returncode != 0 and "enclave name 'bad name'" in proc.stderr
    (tmp_path / "ks2" / "enclaves" / "observer" / "permissions.p7s").write_text("garbage\n")
    proc = run("check", tmp_path / "ks2", check=False)
    assert proc.returncode != 0 and "observer/permissions.p7s: signature does not verify" in proc.stderr


# ---- point 2: the grants and the governance ---------------------------------------------------------------------

def grant(ks, name):
    root = ET.fromstring((enclave_dir(ks, name) / "permissions.xml").read_bytes())
    (g,) = root.findall("permissions/grant")
    assert g.findtext("subject_name") == f"CN={name}"
    return g


def may(ks, name, action, topic, domain=0):
    """Fast DDS's decision for a publish/subscribe of `topic`: the first rule with a matching topic decides."""
    g = grant(ks, name)
    for rule in g:
        if rule.tag not in ("allow_rule", "deny_rule"):
            continue
        ids = [int(i.text) for i in rule.findall("domains/id")]
        ranges = [(int(r.findtext("min")), int(r.findtext("max"))) for r in rule.findall("domains/id_range")]
        if domain not in ids and not any(lo <= domain <= hi for lo, hi in ranges):
            continue
        for criteria in rule.findall(action):
            if any(fnmatch.fnmatchcase(topic, t.text) for t in criteria.findall("topics/topic")):
                return rule.tag == "allow_rule"
    return g.findtext("default") == "ALLOW"


def test_only_the_operator_publishes_target_poses(keystore):
    for topic in ["rt/arm/target_pose", "rt/left/target_pose"]:
        assert may(keystore, "/operator", "publish", topic)
        for other in ["/cdik", "/supervisor", "/observer", "/perception"]:
            assert not may(keystore, other, "publish", topic), f"{other} may publish {topic}"
    assert may(keystore, "/cdik", "subscribe", "rt/arm/target_pose")


def test_only_the_supervisor_sets_parameters(keystore):
    writes = [f"rq/cdik/{s}Request" for s in WRITE_SERVICES] + ["rt/cdik/parameter_updates"]
    for topic in writes:
        assert may(keystore, "/supervisor", "publish", topic)
        for other in ["/cdik", "/operator", "/observer", "/perception"]:
            assert not may(keystore, other, "publish", topic), f"{other} may publish {topic}"
        assert may(keystore, "/cdik", "subscribe", topic)
    for s in WRITE_SERVICES:
        assert may(keystore, "/supervisor", "subscribe", f"rr/cdik/{s}Reply")
        assert not may(keystore, "/observer", "subscribe", f"rr/cdik/{s}Reply")
    # Reading parameters: every authenticated enclave.
    for s in sorted(set(PARAM_SERVICES) - set(WRITE_SERVICES)):
        for name in ENCLAVES:
            assert may(keystore, name, "publish", f"rq/cdik/{s}Request")
            assert may(keystore, name, "subscribe", f"rr/cdik/{s}Reply")


def test_cdik_serves_and_publishes(keystore):
    for s in PARAM_SERVICES:
        assert may(keystore, "/cdik", "subscribe", f"rq/cdik/{s}Request")
        assert may(keystore, "/cdik", "publish", f"rr/cdik/{s}Reply")
        for other in ["/operator", "/supervisor", "/observer", "/perception"]:
            assert not may(keystore, other, "publish", f"rr/cdik/{s}Reply")
    for topic in ["rt/cdik/joint_command", "rt/cdik/status", "rt/parameter_events",
                  "rt/cdik/parameter_update_results", "rt/robot_description", "rt/tf", "rt/tf_static",
                  "rt/cdik/markers", "ros_discovery_info"]:
        assert may(keystore, "/cdik", "publish", topic), topic
    for topic in ["rt/cdik/joint_command", "rt/cdik/status", "rt/cdik/parameter_update_results"]:
        for other in ["/operator", "/supervisor", "/observer", "/perception"]:
            assert not may(keystore, other, "publish", topic), f"{other} may publish {topic}"
    for topic in ["rt/octomap_binary", "rt/octomap_full", "rt/cdik/parameter_updates"]:
        assert may(keystore, "/cdik", "subscribe", topic)


def test_perception_publishes_maps(keystore):
    for topic in ["rt/octomap_binary", "rt/octomap_full"]:
        assert may(keystore, "/perception", "publish", topic)
        for other in ["/cdik", "/operator", "/supervisor", "/observer"]:
            assert not may(keystore, other, "publish", topic)


def test_everyone_reads_commands_status_and_is_a_ros_node(keystore):
    for name in ENCLAVES:
        for topic in ["rt/cdik/joint_command", "rt/cdik/status", "ros_discovery_info", "rt/parameter_events"]:
            assert may(keystore, name, "subscribe", topic), f"{name} may not read {topic}"
        for topic in ["ros_discovery_info", "rt/parameter_events"]:
            assert may(keystore, name, "publish", topic), f"{name} may not publish {topic}"
        assert not may(keystore, name, "publish", "rt/some/other_topic")
        assert not may(keystore, name, "subscribe", "rt/some/other_topic")
        # Every domain Cyclone DDS accepts (0..230), as each test runs on its own.
        assert may(keystore, name, "subscribe", "rt/cdik/status", domain=230)
        assert not may(keystore, name, "subscribe", "rt/cdik/status", domain=231)
        if name == "/cdik":
            continue
        # What rcl needs of every node (its /rosout writer, its own parameter services), and never cdik's services'
        # other side: a real rclpy node in these enclaves is created (tests/ros2/test_secured_rclpy.py).
        assert may(keystore, name, "publish", "rt/rosout"), name
        assert may(keystore, name, "subscribe", "rq/pose_publisher/get_parametersRequest"), name
        assert may(keystore, name, "publish", "rr/pose_publisher/get_parametersReply"), name
        assert not may(keystore, name, "publish", "rr/cdik/get_parametersReply"), name
        assert not may(keystore, name, "subscribe", "rq/cdik/set_parametersRequest"), name


def governance_rule(ks, topic):
    root = ET.fromstring((ks / "enclaves" / "governance.xml").read_bytes())
    (rule,) = root.findall("domain_access_rules/domain_rule")
    for tr in rule.findall("topic_access_rules/topic_rule"):
        if fnmatch.fnmatchcase(topic, tr.findtext("topic_expression")):
            return rule, tr  # the first match decides, as in Fast DDS
    raise AssertionError(f"no governance rule for {topic}")


SENSITIVE = ["rt/arm/target_pose", "rt/cdik/joint_command", "rt/parameter_events", "rt/cdik/parameter_updates",
             "rt/cdik/parameter_update_results", "rq/cdik/set_parametersRequest", "rr/cdik/get_parametersReply"]


@pytest.mark.parametrize("protection", [None, "encrypt", "sign", "none"])
def test_governance(tmp_path, protection):
    ks = tmp_path / "ks"
    run("create", ks, *(["--protection", protection] if protection else []))
    expected = (protection or "encrypt").upper()
    for topic in SENSITIVE:
        domain, tr = governance_rule(ks, topic)
        assert tr.findtext("data_protection_kind") == expected, topic
        assert tr.findtext("enable_read_access_control") == "true"
        assert tr.findtext("enable_write_access_control") == "true"
    assert domain.findtext("allow_unauthenticated_participants") == "false"
    assert domain.findtext("enable_join_access_control") == "true"
    assert domain.findtext("discovery_protection_kind") == "ENCRYPT"
    assert domain.findtext("liveliness_protection_kind") == "ENCRYPT"
    _, tr = governance_rule(ks, "rt/cdik/status")
    assert tr.findtext("topic_expression") == "*" and tr.findtext("enable_read_access_control") == "true"
    # The setting is kept: create again without the option, add an enclave, the governance stays.
    run("create", ks)
    run("add-enclave", ks, "/arm2_operator", "--template", "operator")
    assert governance_rule(ks, "rt/arm/target_pose")[1].findtext("data_protection_kind") == expected
    assert may(ks, "/arm2_operator", "publish", "rt/arm/target_pose")
    run("check", ks)


# ---- Fast DDS itself loads the enclaves ---------------------------------------------------------------------------

PROFILE = """<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="secured" is_default_profile="true">
      <rtps>
        <prefix>{prefix}</prefix>
        <builtin>
          <discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address><port>{port}</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <propertiesPolicy>
          <properties>
{properties}
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
"""


def security_properties(d):
    """The properties rmw_fastrtps sets for an enclave directory (and cdik_node must set)."""
    props = {
        "dds.sec.auth.plugin": "builtin.PKI-DH",
        "dds.sec.auth.builtin.PKI-DH.identity_ca": f"file://{d}/identity_ca.cert.pem",
        "dds.sec.auth.builtin.PKI-DH.identity_certificate": f"file://{d}/cert.pem",
        "dds.sec.auth.builtin.PKI-DH.private_key": f"file://{d}/key.pem",
        "dds.sec.crypto.plugin": "builtin.AES-GCM-GMAC",
        "dds.sec.access.plugin": "builtin.Access-Permissions",
        "dds.sec.access.builtin.Access-Permissions.permissions_ca": f"file://{d}/permissions_ca.cert.pem",
        "dds.sec.access.builtin.Access-Permissions.governance": f"file://{d}/governance.p7s",
        "dds.sec.access.builtin.Access-Permissions.permissions": f"file://{d}/permissions.p7s",
    }
    return "\n".join(f"            <property><name>{k}</name><value>{v}</value></property>" for k, v in props.items())


def free_udp_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_secured_participant(tmp_path, d, permissions=None):
    props = security_properties(d)
    if permissions:
        props = props.replace(f"file://{d}/permissions.p7s", f"file://{permissions}")
    prefix = ".".join(f"{random.randrange(256):02x}" for _ in range(12))
    profile = tmp_path / f"profile-{d.name}-{prefix}.xml"
    profile.write_text(PROFILE.format(prefix=prefix, port=free_udp_port(), properties=props))
    return subprocess.Popen(["fast-discovery-server", "-x", str(profile)], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)


def settle(procs, seconds=3.0):
    """Each process's (exit code or None if still running, output) after `seconds`."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and any(p.poll() is None for p in procs.values()):
        time.sleep(0.1)
    out = {}
    for key, p in procs.items():
        rc = p.poll()
        if rc is None:
            p.terminate()
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        out[key] = (rc, p.stdout.read())
    return out


def test_fastdds_creates_secured_participants(keystore, bad_keystore, tmp_path):
    if shutil.which("fast-discovery-server") is None:
        pytest.skip("fast-discovery-server (Debian fastdds-tools) not installed")
    procs = {name: start_secured_participant(tmp_path, enclave_dir(keystore, name)) for name in ENCLAVES}
    for name in ["/expired", "/wrong_ca"]:
        procs[name] = start_secured_participant(tmp_path, enclave_dir(bad_keystore, name))
    # The operator's identity with the supervisor's permissions: the grant's subject does not match.
    procs["mismatch"] = start_secured_participant(
        tmp_path, enclave_dir(keystore, "/operator"),
        permissions=enclave_dir(keystore, "/supervisor") / "permissions.p7s")
    results = settle(procs)
    for name in ENCLAVES:
        rc, out = results[name]
        assert rc is None and "Server is running" in out and "Error" not in out, \
            f"Fast DDS refused enclave {name} (exit {rc}):\n{out}"
    for name in ["/expired", "/wrong_ca", "mismatch"]:
        rc, out = results[name]
        assert rc not in (None, 0) and "Cannot create participant" in out, \
            f"Fast DDS accepted the bad enclave {name} (exit {rc}):\n{out}"
    assert "validate_local_identity" in results["/expired"][1]
    assert "validate_local_identity" in results["/wrong_ca"][1]
