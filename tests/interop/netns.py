"""Two "hosts" on one machine: Linux network namespaces joined by a veth pair (root needed).

cdik's host is 192.168.229.1 and the peers' host 192.168.229.2 (/24), the addresses the deploy/ files for
unicast peers and the discovery server name. Each namespace has only `lo` and its veth end, so everything between
the two crosses the link (shared memory is off on both sides: Fast DDS UDP-only profiles, Cyclone's Python build
has none). Multicast works only where a route for 224.0.0.0/4 is added (`multicast=True`); without it the veth
ends also have their MULTICAST flag off, so a multicast send has no way out.
"""
import subprocess
from pathlib import Path

from scenario import Host

NODE_ADDRESS = "192.168.229.1"
PEER_ADDRESS = "192.168.229.2"


def _ip(*args, check=True):
    return subprocess.run(["ip", *args], capture_output=True, text=True, check=check)


def unavailable_reason():
    """Why namespaces cannot be made here (None: they can)."""
    probe = f"cdik_probe_{Path('/proc/self').resolve().name}"
    try:
        made = _ip("netns", "add", probe, check=False)
    except FileNotFoundError:
        return "the `ip` command (iproute2) is not installed"
    if made.returncode != 0:
        return f"cannot create a network namespace (`ip netns add`: {made.stderr.strip()}); needs root or CAP_SYS_ADMIN"
    _ip("netns", "del", probe, check=False)
    return None


class TwoHosts:
    def __init__(self, tag, multicast):
        self.node_ns, self.peer_ns = f"cdik_{tag}_n", f"cdik_{tag}_p"
        self.node_if, self.peer_if = f"cdik{tag}n", f"cdik{tag}p"  # interface names: at most 15 characters
        self.multicast = multicast

    def __enter__(self):
        self.down()
        _ip("netns", "add", self.node_ns)
        _ip("netns", "add", self.peer_ns)
        _ip("link", "add", self.node_if, "type", "veth", "peer", "name", self.peer_if)
        for ns, interface, address in [(self.node_ns, self.node_if, NODE_ADDRESS),
                                       (self.peer_ns, self.peer_if, PEER_ADDRESS)]:
            _ip("link", "set", interface, "netns", ns)
            _ip("-n", ns, "link", "set", "lo", "up")
            _ip("-n", ns, "addr", "add", f"{address}/24", "dev", interface)
            _ip("-n", ns, "link", "set", interface, "multicast", "on" if self.multicast else "off")
            _ip("-n", ns, "link", "set", interface, "up")
            if self.multicast:
                _ip("-n", ns, "route", "add", "224.0.0.0/4", "dev", interface)
        return self

    def __exit__(self, *_):
        self.down()

    def down(self):
        for ns in (self.node_ns, self.peer_ns):
            _ip("netns", "del", ns, check=False)  # deletes its veth end, and so the pair

    def host(self, which, env=None):
        ns = self.node_ns if which == "node" else self.peer_ns
        return Host(name=ns, prefix=["ip", "netns", "exec", ns], env=dict(env or {}))

    def link_bytes(self):
        """(received, sent) bytes on the node's veth end."""
        def read(counter):
            out = subprocess.run(["ip", "netns", "exec", self.node_ns, "cat",
                                  f"/sys/class/net/{self.node_if}/statistics/{counter}"],
                                 capture_output=True, text=True, check=True).stdout
            return int(out)
        return read("rx_bytes"), read("tx_bytes")
