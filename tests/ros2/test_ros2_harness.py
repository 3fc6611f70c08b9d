"""Smoke test of the ROS 2 test harness (ros2_support.py) on every available distro and both RMWs.

- the trees unpack once and source into a clean environment whose python3 is Debian's;
- an rclpy talker on one RMW reaches an rclpy listener on the other, and `ros2 topic list -t` on each RMW sees the
  topic (cross-vendor topics work on both distros; services do not, see ../shared/ros2-*/README.md);
- `ros2 topic list -t` on each distro x RMW sees the real cdik_node's topics (Fast DDS 2.9, UDP profile);
- `.ros2()` never hangs: a command that does not finish comes back with rc 124.

Run one case per network namespace (tests/ros2/run_ros2_pytest.sh; ctest does); run directly, the cases share the
host's network and each uses its own domain id.
"""
import concurrent.futures
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import ros2_support as ros2  # noqa: E402

NODES = HERE / "nodes"
# Direction and RMWs of each talker -> listener case; the first is the one `ros2 topic list` also runs on.
CROSS = [("humble", "rmw_fastrtps_cpp", "rmw_cyclonedds_cpp"), ("humble", "rmw_cyclonedds_cpp", "rmw_fastrtps_cpp"),
         ("jazzy", "rmw_fastrtps_cpp", "rmw_cyclonedds_cpp"), ("jazzy", "rmw_cyclonedds_cpp", "rmw_fastrtps_cpp")]
COMBOS = [(distro, rmw) for distro in ros2.DISTROS for rmw in ros2.RMWS]
SHORT = {"rmw_fastrtps_cpp": "fastrtps", "rmw_cyclonedds_cpp": "cyclonedds"}


def _domain(base, index):
    # One domain per case, so that cases run without isolation (plain pytest) do not see each other either.
    return base + index


def test_trees_unpack_once_and_source_cleanly(tmp_path):
    builds = ros2.available_builds()
    if not builds:
        pytest.skip(f"no ROS 2 tarball under {ros2.shared_dir()}")
    for build in builds:
        stamp = build.prefix / ".cdik-unpack.json"
        before = stamp.stat().st_mtime_ns
        assert ros2.unpack(build.distro, ros2.tarball(build.distro)) == build.prefix
        assert stamp.stat().st_mtime_ns == before, "an unchanged tarball must not be unpacked again"
        env = ros2.Ros2Env(build, "rmw_cyclonedds_cpp", 60, tmp_path / build.distro).env
        # setup.bash puts the tree's bin/ in front; right after it, Debian's folders (not pyenv's, not the venv's).
        tree_bin = f"{build.prefix}/bin:"
        assert env["PATH"].startswith(tree_bin + ros2.SYSTEM_PATH), env["PATH"]
        assert env["AMENT_PREFIX_PATH"].split(":")[0] == str(build.prefix)
        assert env["ROS_DISTRO"] == build.distro
        assert "ROS_LOCALHOST_ONLY" not in env and "VIRTUAL_ENV" not in env
        python = ros2.run(["bash", "-c", "command -v python3"], 10, env=env).stdout.strip()
        assert python == ros2.DEBIAN_PYTHON, f"{build.distro}: python3 is {python}, not Debian's"


@pytest.mark.parametrize("distro,talker_rmw,listener_rmw", CROSS,
                         ids=[f"{d}-{SHORT[a]}-to-{SHORT[b]}" for d, a, b in CROSS])
def test_talker_listener_across_rmws(distro, talker_rmw, listener_rmw, tmp_path):
    build = ros2.require_ros2(distro)
    domain = _domain(60, CROSS.index((distro, talker_rmw, listener_rmw)))
    topic = "/harness_chatter"
    with ros2.Ros2Env(build, talker_rmw, domain, tmp_path / "talker") as talker_env, \
            ros2.Ros2Env(build, listener_rmw, domain, tmp_path / "listener") as listener_env:
        listener = listener_env.python(NODES / "listener.py", [topic, "--count", "3", "--timeout", "20"])
        talker = talker_env.python(NODES / "talker.py", [topic, "--rate", "20"])
        # Each node reports the RMW it really loaded: proof that RMW_IMPLEMENTATION reached it.
        ros2.wait_for_output(talker, f"talker up: rmw {talker_rmw}", 15)
        ros2.wait_for_output(listener, f"listener up: rmw {listener_rmw}", 15)
        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            listings = list(pool.map(lambda env: ros2.wait_for_topics(env, [topic], timeout=15),
                                     [talker_env, listener_env]))
        for listing in listings:
            assert listing[topic] == ["std_msgs/msg/String"], listing
        code = ros2.wait_for(lambda: listener.poll() is not None, 20, what="listener to finish") and listener.returncode
        assert code == 0, f"listener on {listener_rmw} got too little from {talker_rmw}:\n{listener.output()}"
        assert "heard: hello" in listener.output()


@pytest.mark.parametrize("distro,rmw", COMBOS, ids=[f"{d}-{SHORT[r]}" for d, r in COMBOS])
def test_cdik_node_topics_listed(distro, rmw, tmp_path):
    build = ros2.require_ros2(distro)
    ros2.require_cdik("cdik_node")
    domain = _domain(70, COMBOS.index((distro, rmw)))
    with ros2.CdikNode(domain, tmp_path / "cdik") as node, ros2.Ros2Env(build, rmw, domain, tmp_path / "ros") as env:
        ros2.wait_for_output(node.child, r"DDS participant \S+ on domain", 15)
        listing = ros2.wait_for_topics(env, ros2.CDIK_TOPICS, timeout=20)
        print(f"\n{distro} {rmw}: ros2 topic list -t ->\n" +
              "\n".join(f"  {name} {types}" for name, types in sorted(listing.items())))
        for name, kind in ros2.CDIK_TOPICS.items():
            assert listing[name] == [kind], f"{name}: {listing[name]}"
        assert node.child.poll() is None, f"cdik_node died:\n{node.output()}"


def test_ros2_command_timeout_returns_124(tmp_path):
    builds = [b for b in ros2.DISTROS if ros2.ros2_unavailable_reason(b) is None]
    if not builds:
        pytest.skip("no ROS 2 distro available")
    env = ros2.Ros2Env(ros2.require_ros2(builds[0]), "rmw_cyclonedds_cpp", 79, tmp_path)
    # echo on a topic nobody publishes never ends by itself.
    done = env.ros2(["topic", "echo", "/harness_nobody", "std_msgs/msg/String"], timeout=2)
    assert done.returncode == ros2.TIMEOUT_RC, done
    assert "--no-daemon" in done.args, done.args


def test_isolated_namespace():
    # What run_ros2_pytest.sh promises: loopback only (MULTICAST on) and a /dev/shm of our own.
    if ros2.isolation() != "netns":
        pytest.skip(f"not run in a namespace of its own (isolation: {ros2.isolation()}); use run_ros2_pytest.sh")
    links = ros2.run(["ip", "-o", "link", "show"], 10).stdout.splitlines()
    assert len(links) == 1 and ": lo:" in links[0] and "MULTICAST" in links[0], links
    mounts = [line.split() for line in Path("/proc/self/mountinfo").read_text().splitlines()]
    shm = [m for m in mounts if m[4] == "/dev/shm"]
    assert shm and shm[-1][-2] == "cdik_ros2_shm", f"/dev/shm is not the private tmpfs: {shm}"
