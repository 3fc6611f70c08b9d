"""Across hosts: cdik and its peers in two network namespaces joined by a veth pair, UDP only (netns.py).

(a) test_multicast_discovery: the scenario (scenario.py) with default discovery (multicast SPDP), the node on
    its UDP-only profile `cdik_participant_udp`, Cyclone on its defaults.
(b) test_unicast_peer_lists: the scenario with multicast impossible (no route, MULTICAST off on the link): the
    node's peers from deploy/fastdds-unicast-peers.xml (Fast DDS initial peers, no multicast locators), the
    Python side's from deploy/cyclonedds-unicast-peers.xml (Cyclone `Peers`, AllowMulticast false).
(c) test_fast_dds_discovery_server: cdik_node and the project's C++ cdik-operator / cdik-listener as clients of
    a `fastdds discovery` server (deploy/fastdds-discovery-server.xml), multicast impossible: nothing is found
    before the server runs, everything after.
Each checks that the traffic crossed the link (the veth's byte counters). Skipped (exit 77 through ctest) when
network namespaces cannot be created here.
"""
import json
import os
import re
import shutil
import signal
import time

import pytest

import netns
import scenario
from scenario import Processes, check_scenario, run_scenario, wait_for

DEPLOY = scenario.SOURCE_DIR / "deploy"
REASON = netns.unavailable_reason()
pytestmark = pytest.mark.skipif(REASON is not None, reason=f"network namespaces unavailable: {REASON}")


def tag(index):
    return f"{os.getpid() % 10000}{index}"


def check_link(hosts, before, report, minimum=200_000):
    received, sent = (now - then for now, then in zip(hosts.link_bytes(), before))
    report["bytes over the veth (node received / sent)"] = (received, sent)
    assert received > minimum and sent > minimum, f"too little traffic crossed the link: {received} / {sent} B"


def run_and_check(tmp_path, hosts, domain, node_extra, node_env=None, peer_env=None):
    report = {}
    try:
        before = hosts.link_bytes()
        result = run_scenario(tmp_path, domain, hosts.host("node", node_env), hosts.host("peer", peer_env),
                              node_profile_extra=node_extra)
        check_link(hosts, before, report)
        check_scenario(result, report)
    finally:
        print("measured:", json.dumps(report, indent=1))


def test_multicast_discovery(tmp_path):
    with netns.TwoHosts(tag(1), multicast=True) as hosts:
        run_and_check(tmp_path, hosts, 220, ", participant_profile: cdik_participant_udp")


def commands_arrive(directory, hosts, domain, node_env, peer_env, name):
    """True when a Python command listener on the peers' host receives cdik's commands within 8 s."""
    procs = Processes(directory)
    try:
        config = directory / f"{name}.yaml"
        config.write_text(f"dds: {{domain_id: {domain}, participant_profile: cdik_participant_unicast_peers}}\n"
                          "startup: {first_pose_wait: 0}\n")
        procs.start(f"{name}_node", [scenario.NODE, "--config", config], hosts.host("node", node_env))
        listener = procs.python_node(f"{name}_listener", "command_listener.py",
                                     ["--domain", domain, "--duration", "1", "--wait", "8"],
                                     hosts.host("peer", peer_env))
        listener.wait(60)
        return "first command received" in listener.output()
    finally:
        procs.stop_all()


def test_unicast_peer_lists(tmp_path):
    node_env = {"FASTRTPS_DEFAULT_PROFILES_FILE": str(DEPLOY / "fastdds-unicast-peers.xml")}
    peer_env = {"CYCLONEDDS_URI": f"file://{DEPLOY / 'cyclonedds-unicast-peers.xml'}"}
    with netns.TwoHosts(tag(2), multicast=False) as hosts:
        run_and_check(tmp_path, hosts, 221, ", participant_profile: cdik_participant_unicast_peers",
                      node_env=node_env, peer_env=peer_env)
        # Each side's list works on its own: the node's profile without its initial peers still discovers the
        # peers through Cyclone's list; and without either list nothing is found (no multicast leaks through).
        xml = (DEPLOY / "fastdds-unicast-peers.xml").read_text()
        without_peers = re.sub(r"<initialPeersList>.*?</initialPeersList>", "", xml, flags=re.S)
        assert without_peers != xml, "no <initialPeersList> in deploy/fastdds-unicast-peers.xml"
        (tmp_path / "no-initial-peers.xml").write_text(without_peers)
        node_alone = {"FASTRTPS_DEFAULT_PROFILES_FILE": str(tmp_path / "no-initial-peers.xml")}
        assert commands_arrive(tmp_path, hosts, 223, node_alone, peer_env, "cyclone_peers_only"), \
            "Cyclone's Peers list alone did not find the node"
        assert not commands_arrive(tmp_path, hosts, 224, node_alone, {}, "no_peer_lists"), \
            "discovered with no peer list and no multicast: the test does not isolate multicast"


def test_fast_dds_discovery_server(tmp_path):
    fastdds = shutil.which("fastdds")
    if fastdds is None:
        pytest.skip("the `fastdds` CLI (Debian package fastdds-tools) is not installed")
    scenario.require_executables()
    profiles = str(DEPLOY / "fastdds-discovery-server.xml")
    env = {"FASTRTPS_DEFAULT_PROFILES_FILE": profiles}
    client = "cdik_participant_discovery_client"
    domain = 222
    report = {}
    with netns.TwoHosts(tag(3), multicast=False) as hosts:
        procs = Processes(tmp_path)
        try:
            before = hosts.link_bytes()
            config = tmp_path / "cdik.yaml"
            config.write_text(f"dds: {{domain_id: {domain}, participant_profile: {client}}}\n"
                              "startup: {first_pose_wait: 60}\n")
            node = procs.start("node", [scenario.NODE, "--config", config], hosts.host("node", env))
            summary = tmp_path / "listener.json"
            listener = procs.start("listener", [scenario.LISTENER, "--domain", domain, "--participant-profile",
                                                client, "--duration", "5", "--wait-first", "90",
                                                "--summary-json", summary], hosts.host("peer", env))
            # Without the server nobody finds anybody (no multicast, no peer list): the node logs every match.
            wait_for(lambda: "DDS participant" in node.output(), 30, "the node's participant", [node])
            time.sleep(3.0)
            assert "matched" not in node.output(), "discovered without the discovery server:\n" + node.output()
            server = procs.start("server", [fastdds, "discovery", "-x", f"cdik_discovery_server@{profiles}"],
                                 hosts.host("node"))
            operator = procs.start("operator", [scenario.OPERATOR, "--domain", domain, "--participant-profile",
                                                client, "--duration", "6"], hosts.host("peer", env))
            assert operator.wait(120) == 0, operator.output() + node.output()[-3000:] + server.output()
            assert listener.wait(60) == 0, listener.output()
            assert node.stop(signal.SIGINT, 20) == 0, node.output()[-3000:]
            server.stop(signal.SIGINT)
            result = json.loads(summary.read_text())
            report.update({k: result.get(k) for k in ("rate_hz", "commands", "gaps_over_deadline", "states")})
            check_link(hosts, before, report)
            assert 124.0 <= result["rate_hz"] <= 126.0, result
            assert result["joint_names"] == scenario.UR_JOINTS, result
            assert "TRACKING" in result["states"], result
            assert result["gaps_over_deadline"] <= scenario.MAX_MISSES, result
        finally:
            procs.stop_all()
            print("measured:", json.dumps(report, indent=1))
