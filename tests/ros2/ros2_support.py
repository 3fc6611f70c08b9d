"""Support for pytest tests against real ROS 2 (the minimal Humble and Jazzy builds in ../shared/ros2-*/).

The tests run in the project's venv (pyenv CPython); every ROS 2 process runs with Debian's /usr/bin/python3,
the interpreter the trees were built for (another one cannot load their extension modules).

- shared_dir(), available_builds(): the tarballs in ../shared, each unpacked once into the build folder.
- require_ros2(distro): the Ros2Build, or a pytest skip that says what is missing.
- Ros2Env(build, rmw, domain_id, log_dir): the sourced environment, `ros2 ...` under a timeout, rclpy scripts as
  children in their own process groups.
- build_ros2_package(build, source, work_dir): an ament_cmake package (cdik_msgs) built on a tree with plain CMake;
  Ros2Env(..., overlays=[install]) then sources it.
- start_process() / stop_process() / wait_for() / wait_for_output(): children with their output in files and
  waiting for conditions instead of fixed sleeps; cdik_executable() / CdikNode for the real node.

Network isolation is not done here but by run_ros2_pytest.sh (each ctest case in its own network and mount
namespace, private /dev/shm); isolation() says which one this process runs in.
"""
import fcntl
import functools
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

REPO_DIR = Path(__file__).resolve().parents[2]
DISTROS = ("humble", "jazzy")
RMWS = ("rmw_fastrtps_cpp", "rmw_cyclonedds_cpp")
DEBIAN_PYTHON = "/usr/bin/python3"
# Debian's tools before anything else (pyenv shims, the venv): setup.bash and the ros2 script take `python3`
# from PATH.
SYSTEM_PATH = "/usr/bin:/bin:/usr/sbin:/sbin"
TIMEOUT_RC = 124  # what coreutils' timeout returns; .ros2() returns it when it had to kill the command

# Variables of the caller's environment that would change what the ROS trees do; dropped before sourcing so that
# a developer's own ROS install, venv or DDS configuration cannot leak into a test.
_FOREIGN_VARIABLES = re.compile(
    r"^(PYTHONPATH|PYTHONHOME|PYTHONSTARTUP|VIRTUAL_ENV|PYENV_VERSION|AMENT_.*|COLCON_.*|CMAKE_PREFIX_PATH|"
    r"LD_LIBRARY_PATH|LD_PRELOAD|ROS_.*|RMW_.*|RCUTILS_.*|RCL_.*|FASTRTPS_.*|FASTDDS_.*|CYCLONEDDS_.*|"
    r"CDIK_QOS_FILE)$")
# Set by run_ros2_pytest.sh: "netns" inside a private network + mount namespace, "none" where unshare failed.
ISOLATION_VARIABLE = "CDIK_ROS2_ISOLATION"


# ----------------------------------------------------------------------------------------------- where things are

def _env_path(name, default):
    value = os.environ.get(name, "")
    # ctest passes configured-but-empty variables as "": treat them as unset.
    return Path(value) if value else default


def shared_dir():
    """../shared beside the checkout (or $CDIK_SHARED_DIR). It may be absent: a user's clone has none."""
    return _env_path("CDIK_SHARED_DIR", REPO_DIR.parent / "shared")


def ros2_dir():
    """Where the trees are unpacked, one folder per distro ($CDIK_ROS2_DIR, default <repo>/build/ros2)."""
    return _env_path("CDIK_ROS2_DIR", REPO_DIR / "build" / "ros2")


def build_dir():
    """The cdik build folder (its binaries; scratch space for tests)."""
    return _env_path("CDIK_BUILD_DIR", REPO_DIR / "build")


def isolation():
    """'netns' (own network + mount namespace, private /dev/shm), 'none' (run_ros2_pytest.sh could not unshare)
    or 'unknown' (pytest started some other way: the host's network, shared with other tests)."""
    return os.environ.get(ISOLATION_VARIABLE, "unknown")


def tarball(distro):
    """The distro's tarball in ../shared, or None."""
    folder = shared_dir() / f"ros2-{distro}"
    found = sorted(folder.glob(f"ros2-{distro}-*.tar.xz")) if folder.is_dir() else []
    return found[0] if found else None


@dataclass(frozen=True)
class Ros2Build:
    distro: str   # 'humble' | 'jazzy'
    prefix: Path  # the unpacked install tree (has setup.bash)

    @property
    def shared_folder(self):
        return shared_dir() / f"ros2-{self.distro}"


# ------------------------------------------------------------------------------------------------------ unpacking

_STAMP_NAME = ".cdik-unpack.json"
_sha_cache = {}


def _tarball_identity(path):
    """{'tarball', 'size', 'sha256'}; the hash is cached per (path, size, mtime) so that a session pays it once."""
    st = path.stat()
    key = (str(path), st.st_size, st.st_mtime_ns)
    if key not in _sha_cache:
        digest = hashlib.sha256()
        with open(path, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                digest.update(block)
        _sha_cache[key] = digest.hexdigest()
    return {"tarball": path.name, "size": st.st_size, "sha256": _sha_cache[key]}


def _read_stamp(prefix):
    try:
        return json.loads((prefix / _STAMP_NAME).read_text())
    except (OSError, ValueError):
        return None


class _FileLock:
    """An exclusive flock on a file, waited for at most `timeout` s (another session may be unpacking)."""

    def __init__(self, path, timeout):
        self.path, self.timeout = path, timeout

    def __enter__(self):
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "a")
        deadline = time.monotonic() + self.timeout
        while True:
            try:
                fcntl.flock(self._file, fcntl.LOCK_EX | fcntl.LOCK_NB)
                return self
            except BlockingIOError:
                if time.monotonic() > deadline:
                    self._file.close()
                    raise TimeoutError(f"{self.path} stayed locked for {self.timeout} s")
                time.sleep(0.1)

    def __exit__(self, *_):
        fcntl.flock(self._file, fcntl.LOCK_UN)
        self._file.close()


def unpack(distro, archive, timeout=300):
    """Unpacks `archive` into ros2_dir()/<distro> unless the tree there came from the same tarball (size and
    sha256 in its stamp). The tree is extracted into a temporary folder beside it and renamed into place, stamp
    included, so a killed unpack leaves either the old tree or none, never half of one. Returns the prefix."""
    root = ros2_dir()
    prefix = root / distro
    identity = _tarball_identity(archive)
    if _read_stamp(prefix) == identity:
        return prefix
    with _FileLock(root / f".{distro}.lock", timeout):
        if _read_stamp(prefix) == identity:  # another process unpacked it while we waited
            return prefix
        # Leftovers of killed runs: only ever touched under the lock.
        for stale in root.glob(f".{distro}.*.tmp"):
            shutil.rmtree(stale, ignore_errors=True)
        work = Path(tempfile.mkdtemp(prefix=f".{distro}.unpack.", suffix=".tmp", dir=root))
        try:
            subprocess.run(["tar", "-xJf", str(archive), "-C", str(work)], check=True, timeout=timeout,
                           capture_output=True, text=True)
            tops = [p for p in work.iterdir()]
            if len(tops) != 1 or not (tops[0] / "setup.bash").is_file():
                raise RuntimeError(f"{archive}: expected one top folder with setup.bash, found {tops}")
            (tops[0] / _STAMP_NAME).write_text(json.dumps(identity))
            if prefix.exists() or prefix.is_symlink():
                old = Path(tempfile.mkdtemp(prefix=f".{distro}.old.", suffix=".tmp", dir=root))
                prefix.rename(old / "tree")
            tops[0].rename(prefix)
        except subprocess.CalledProcessError as error:
            raise RuntimeError(f"unpacking {archive} failed: {error.stderr.strip()}") from error
        finally:
            for leftover in [work, *root.glob(f".{distro}.old.*.tmp")]:
                shutil.rmtree(leftover, ignore_errors=True)
    _sourced_environment.cache_clear()  # a new tree: the cached environment may name files that changed
    return prefix


def available_builds():
    """Every distro whose tarball is in ../shared, unpacked (once) and ready to source."""
    builds = []
    for distro in DISTROS:
        archive = tarball(distro)
        if archive is not None:
            builds.append(Ros2Build(distro, unpack(distro, archive)))
    return builds


# ------------------------------------------------------------------------------------------- Debian and skipping

def debian_packages(distro):
    """The Debian runtime packages the distro's README lists (its debian-packages.txt), or [] when absent."""
    listing = shared_dir() / f"ros2-{distro}" / "debian-packages.txt"
    if not listing.is_file():
        return []
    names = []
    for line in listing.read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        names.extend(line.split())
    return names


def missing_debian_packages(packages):
    """The names in `packages` that dpkg does not list as installed (one dpkg-query call: it reads only the local
    database)."""
    if not packages:
        return []
    if shutil.which("dpkg-query") is None:
        return list(packages)
    out = subprocess.run(["dpkg-query", "-W", "-f=${Package} ${db:Status-Status}\\n", *packages],
                         capture_output=True, text=True, timeout=30).stdout
    installed = {line.split()[0].split(":")[0] for line in out.splitlines() if line.endswith(" installed")}
    return [name for name in packages if name.split(":")[0] not in installed]


def ros2_unavailable_reason(distro):
    """Why ROS 2 `distro` cannot run here (None: it can). Does not unpack."""
    if not shared_dir().is_dir():
        return f"no ../shared folder ({shared_dir()}; set CDIK_SHARED_DIR): the ROS 2 test equipment is absent"
    if tarball(distro) is None:
        return f"no ROS 2 {distro} tarball in {shared_dir() / f'ros2-{distro}'}"
    if not Path(DEBIAN_PYTHON).is_file():
        return f"no {DEBIAN_PYTHON} (Debian's python3): the ROS 2 trees are built for it"
    missing = missing_debian_packages(debian_packages(distro))
    if missing:
        return (f"ROS 2 {distro} needs Debian packages that are not installed: {' '.join(missing)} "
                f"(run deploy/install-deps.sh as root)")
    return None


def require_ros2(distro):
    """The unpacked build of `distro`, or a pytest skip naming what is missing."""
    import pytest  # only the tests need it; the rest of this module works without pytest
    reason = ros2_unavailable_reason(distro)
    if reason:
        pytest.skip(reason)
    return Ros2Build(distro, unpack(distro, tarball(distro)))


# ---------------------------------------------------------------------------------------------------- processes

class Child(subprocess.Popen):
    """A child process with its stdout and stderr in files under a log folder (pipes would fill and block a chatty
    child nobody reads). It leads its own process group, so stopping it stops what it started too."""

    name = ""
    stdout_path = stderr_path = None

    def output(self):
        """Everything it printed so far, stdout then stderr."""
        return "".join(p.read_text(errors="replace") for p in (self.stdout_path, self.stderr_path) if p.exists())


def start_process(cmd, log_dir, name, env=None, cwd=None):
    """Starts `cmd` with its output in <log_dir>/<name>.stdout|.stderr, in a new session (its own process group,
    and no controlling terminal whose ^C would reach it)."""
    log_dir = Path(log_dir)
    log_dir.mkdir(parents=True, exist_ok=True)
    stdout_path, stderr_path = log_dir / f"{name}.stdout", log_dir / f"{name}.stderr"
    with open(stdout_path, "w") as out, open(stderr_path, "w") as err:  # the child keeps its own copies
        child = Child([str(c) for c in cmd], stdout=out, stderr=err, stdin=subprocess.DEVNULL, env=env, cwd=cwd,
                      start_new_session=True)
    child.name, child.stdout_path, child.stderr_path = name, stdout_path, stderr_path
    return child


def _signal_group(child, number):
    try:
        os.killpg(child.pid, number)
    except ProcessLookupError:
        pass


def stop_process(child, timeout=5.0):
    """SIGINT to its process group (rclpy and cdik_node shut down cleanly on it), SIGKILL after `timeout` s.
    Returns the exit code (negative: the signal that ended it)."""
    if child.poll() is None:
        _signal_group(child, signal.SIGINT)
        try:
            child.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            _signal_group(child, signal.SIGKILL)
            child.wait(timeout=timeout)
    # Whatever it left running in its group (the child itself has exited by now).
    _signal_group(child, signal.SIGKILL)
    return child.returncode


def wait_for(condition, timeout, interval=0.05, what="condition"):
    """Polls `condition()` until it returns something true (returned) or `timeout` s pass (TimeoutError)."""
    deadline = time.monotonic() + timeout
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() > deadline:
            raise TimeoutError(f"{what} not met within {timeout} s")
        time.sleep(interval)


def wait_for_output(child, pattern, timeout):
    """Waits until the child's output matches the regex `pattern`; returns the match. Fails early (with the
    output) when the child exits first."""
    regex = re.compile(pattern)
    deadline = time.monotonic() + timeout
    while True:
        match = regex.search(child.output())
        if match:
            return match
        if child.poll() is not None:
            match = regex.search(child.output())  # it may have printed it just before exiting
            if match:
                return match
            raise AssertionError(f"{child.name} exited ({child.returncode}) before printing /{pattern}/:\n"
                                 f"{child.output()}")
        if time.monotonic() > deadline:
            raise AssertionError(f"{child.name} did not print /{pattern}/ within {timeout} s:\n{child.output()}")
        time.sleep(0.05)


def run(cmd, timeout, env=None, cwd=None):
    """Runs `cmd` to completion in its own process group with text stdout/stderr. Never hangs: after `timeout` s
    the whole group is killed and a CompletedProcess with returncode 124 and whatever it printed is returned."""
    proc = subprocess.Popen([str(c) for c in cmd], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            stdin=subprocess.DEVNULL, env=env, cwd=cwd, text=True, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=timeout)
        code = proc.returncode
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        try:
            # A grandchild that left the group could still hold the pipes open: bound this wait too.
            out, err = proc.communicate(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, err = "", ""
        code = TIMEOUT_RC
        err = (err or "") + f"\n[ros2_support: killed after {timeout} s]\n"
    return subprocess.CompletedProcess(proc.args, code, out or "", err or "")


# ------------------------------------------------------------------------------------------------ the ROS 2 side

def _clean_path():
    """PATH with Debian's folders first and without pyenv's or this venv's: CMake's FindPythonInterp tries
    python3.6, python3.7, ... in turn, and a pyenv shim of that name answers (and then fails) before
    /usr/bin/python3 is reached."""
    venv = sys.prefix + "/" if sys.prefix != sys.base_prefix else None
    rest = [p for p in os.environ.get("PATH", "").split(":")
            if p and p not in SYSTEM_PATH.split(":") and "/.pyenv/" not in p + "/"
            and not (venv and (p + "/").startswith(venv))]
    return ":".join([SYSTEM_PATH, *rest])


@functools.lru_cache(maxsize=None)
def _sourced_environment(prefix, overlays=()):
    """The environment after `source <prefix>/setup.bash` (then each overlay's local_setup.bash, e.g. a package
    built on top), from a clean start (see _FOREIGN_VARIABLES), computed once per tree and overlays: sourcing runs
    several Python helpers and takes ~0.3 s."""
    base = {k: v for k, v in os.environ.items() if not _FOREIGN_VARIABLES.match(k)}
    base["PATH"] = _clean_path()
    script = 'source "$1/setup.bash" >/dev/null || exit 3; shift; ' \
             'for o in "$@"; do source "$o/local_setup.bash" >/dev/null || exit 4; done; exec env -0'
    done = subprocess.run(["/bin/bash", "--noprofile", "--norc", "-c", script, "bash", str(prefix),
                           *map(str, overlays)], env=base, capture_output=True, timeout=60)
    if done.returncode != 0:
        raise RuntimeError(f"sourcing {prefix}/setup.bash {' '.join(map(str, overlays))} failed "
                           f"({done.returncode}): {done.stderr.decode(errors='replace')}")
    env = {}
    for entry in done.stdout.decode().split("\0"):
        name, sep, value = entry.partition("=")
        # Exported bash functions and bash's own bookkeeping are no part of the environment a program needs.
        if sep and not name.startswith("BASH_FUNC_") and name not in ("_", "SHLVL", "OLDPWD"):
            env[name] = value
    return env


@functools.lru_cache(maxsize=None)
def _no_daemon_verbs(prefix):
    """{(command, verb)} of the `ros2` verbs of this tree that accept --no-daemon: those whose argument parser
    takes ros2cli.node.strategy.add_arguments. Read from the tree instead of a table, because it differs between
    distros. Measured: Humble and Jazzy: topic echo/find/info/list/type, node list/info, param
    delete/describe/dump/get/list/load/set, service list; Jazzy also service info. Verbs that use the graph
    WITHOUT offering it (service find/type, Jazzy's service echo) spawn a daemon: Ros2Env.close() stops it."""
    found = set()
    for path in Path(prefix).glob("lib/python3*/site-packages/ros2*/verb/*.py"):
        if re.search(r"from ros2cli\.node\.strategy import add_arguments\b", path.read_text(errors="replace")):
            found.add((path.parent.parent.name[len("ros2"):], path.stem))
    return frozenset(found)


@functools.lru_cache(maxsize=None)
def _daemon_spawning_verbs(prefix):
    """{(command, verb)} that use the graph through NodeStrategy but have no --no-daemon (see above)."""
    found = set()
    for path in Path(prefix).glob("lib/python3*/site-packages/ros2*/verb/*.py"):
        if "NodeStrategy" in path.read_text(errors="replace"):
            found.add((path.parent.parent.name[len("ros2"):], path.stem))
    return frozenset(found - _no_daemon_verbs(prefix))


class Ros2Env:
    """One ROS 2 participant configuration: distro tree, RMW, domain and log folder.

    fastdds_builtin_transports: FASTDDS_BUILTIN_TRANSPORTS for rmw_fastrtps_cpp (e.g. "UDPv4"); only Fast DDS
    2.13 and later read it (the Jazzy tree's 2.14.6, not Humble's Debian 2.9.1). Unset by default, so Jazzy's
    Fast DDS uses its default transports, shared memory included (cdik's default profile has none: 2.9.1 and 2.14.6
    on one /dev/shm abort the 2.9.1 side, README of ros2-jazzy).
    overlays: install prefixes of packages built on this tree (build_ros2_package); their local_setup.bash is
    sourced after the tree's setup.bash.
    prefix: a command every process is started under, e.g. `ip netns exec <ns>` (tests/interop/netns.py hosts).
    """

    def __init__(self, build, rmw, domain_id, log_dir, fastdds_builtin_transports=None, extra_env=None,
                 overlays=(), prefix=()):
        if rmw not in RMWS:
            raise ValueError(f"rmw must be one of {RMWS}, not {rmw!r}")
        if not 0 <= int(domain_id) <= 232:  # beyond 232 the RTPS ports pass 65535 (ros2-jazzy README)
            raise ValueError(f"domain_id {domain_id} outside 0..232")
        self.build, self.rmw, self.domain_id = build, rmw, int(domain_id)
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        env = dict(_sourced_environment(build.prefix, tuple(Path(o) for o in overlays)))
        env.update({"ROS_DOMAIN_ID": str(self.domain_id), "RMW_IMPLEMENTATION": rmw,
                    "ROS_LOG_DIR": str(self.log_dir / "ros"),
                    # Output reaches the files (and a killed command's captured text) as it is printed.
                    "PYTHONUNBUFFERED": "1"})
        # Discovery must reach other processes (cdik, the other distro): no localhost-only modes. The network
        # namespace is what keeps tests apart.
        env.pop("ROS_LOCALHOST_ONLY", None)
        env.pop("ROS_AUTOMATIC_DISCOVERY_RANGE", None)
        if fastdds_builtin_transports:
            env["FASTDDS_BUILTIN_TRANSPORTS"] = fastdds_builtin_transports
        env.update(extra_env or {})
        self.env = env
        self.prefix = [str(p) for p in prefix]
        self._children = []
        self._daemon_used = False

    def __repr__(self):
        return f"Ros2Env({self.build.distro}, {self.rmw}, domain {self.domain_id})"

    def ros2(self, args, timeout=30.0, no_daemon=True):
        """`ros2 <args>` to completion; CompletedProcess with text stdout/stderr, returncode 124 after a timeout.
        Adds --no-daemon to every verb that accepts it, so no daemon outlives the test or answers from a stale
        graph: in both trees topic echo/find/info/list/type, node info/list, param delete/describe/dump/get/list/
        load/set, service list, and in Jazzy also service info (read from the tree: _no_daemon_verbs). The other
        verbs either need no graph (interface, pkg, topic pub/hz, service call, ...) or cannot go without a
        daemon (service find/type, Jazzy's service echo): close() stops the daemon those start."""
        args = [str(a) for a in args]
        verb_at = [i for i, a in enumerate(args) if not a.startswith("-")][:2]
        key = tuple(args[i] for i in verb_at)
        if no_daemon and key in _no_daemon_verbs(self.build.prefix) and "--no-daemon" not in args:
            args.insert(verb_at[1] + 1, "--no-daemon")  # right after the verb: an option of the verb's parser
        if key in _daemon_spawning_verbs(self.build.prefix):
            self._daemon_used = True
        return run([*self.prefix, "ros2", *args], timeout, env=self.env)

    def python(self, script, args=(), name=None):
        """Starts `/usr/bin/python3 script args...` (an rclpy node) as a Child in its own process group, output in
        the log folder."""
        name = name or f"{Path(script).stem}-{len(self._children)}"
        child = start_process([*self.prefix, DEBIAN_PYTHON, script, *args], self.log_dir, name, env=self.env)
        self._children.append(child)
        return child

    def stop(self, child, timeout=5.0):
        """SIGINT, then SIGKILL after `timeout` s; returns the exit code."""
        return stop_process(child, timeout)

    def close(self):
        """Stops every child still running and a daemon a daemon-only verb may have started."""
        for child in self._children:
            self.stop(child)
        if self._daemon_used:
            run([*self.prefix, "ros2", "daemon", "stop"], 15, env=self.env)
            self._daemon_used = False

    def __enter__(self):
        return self

    def __exit__(self, *_):
        self.close()


def topic_list(ros2_env, timeout=10.0):
    """{topic: [types]} from `ros2 topic list -t`."""
    done = ros2_env.ros2(["topic", "list", "-t"], timeout=timeout)
    topics = {}
    for line in done.stdout.splitlines():
        match = re.match(r"^(\S+)\s+\[(.*)\]\s*$", line.strip())
        if match:
            topics[match.group(1)] = [t.strip() for t in match.group(2).split(",")]
    return topics


def wait_for_topics(ros2_env, wanted, timeout=20.0):
    """Repeats `ros2 topic list -t` until every topic in `wanted` is listed (discovery takes its time, and the
    first match can take ~3 s); returns the last listing. AssertionError with that listing otherwise."""
    wanted = set(wanted)
    deadline = time.monotonic() + timeout
    last = {}
    while True:
        last = topic_list(ros2_env, timeout=max(5.0, min(15.0, deadline - time.monotonic() + 5)))
        if wanted <= set(last) or time.monotonic() > deadline:
            break
    missing = wanted - set(last)
    assert not missing, f"{ros2_env}: `ros2 topic list -t` lacks {sorted(missing)}; it listed {last}"
    return last


# ------------------------------------------------------------------------------------ packages built on a tree

def build_ros2_package(build, source, work_dir, jobs=2, timeout=900, cmake_args=()):
    """Builds the ament_cmake package at `source` against the tree `build`, the way colcon would but with plain
    CMake (colcon is not in the trees): configure, build, install into <work_dir>/install. Returns that install
    prefix; source <prefix>/local_setup.bash (Ros2Env(overlays=[prefix])) to use it.

    An install made from the same tree, the same package files and the same arguments is used as it is (each
    ctest case is its own pytest session: they share it). Otherwise the build folder is kept when only the package
    files changed (an incremental build takes seconds) and thrown away when the tree, the source folder or the
    arguments changed; the install folder is made afresh, so it never keeps a removed interface. A file lock keeps
    two sessions out of one folder. Output: <work_dir>/build.log."""
    source, work_dir = Path(source).resolve(), Path(work_dir)
    build_folder, install = work_dir / "build", work_dir / "install"
    files = hashlib.sha256()
    for path in sorted(p for p in source.rglob("*") if p.is_file()):
        files.update(f"{path.relative_to(source)}\0".encode() + path.read_bytes() + b"\0")
    configuration = {"tree": _read_stamp(build.prefix), "source": str(source), "jobs": jobs,
                     "cmake_args": list(map(str, cmake_args))}
    with _FileLock(work_dir.parent / f".{work_dir.name}.lock", timeout):
        stamp_file = work_dir / "stamp.json"
        try:
            previous = json.loads(stamp_file.read_text())
        except (OSError, ValueError):
            previous = {}
        if previous.get("configuration") == configuration and previous.get("files") == files.hexdigest() \
                and (install / "local_setup.bash").is_file():
            return install
        if previous.get("configuration") != configuration:
            shutil.rmtree(work_dir, ignore_errors=True)
        work_dir.mkdir(parents=True, exist_ok=True)
        # The build folder's configuration now, but no finished install until this build has succeeded.
        stamp_file.write_text(json.dumps({"configuration": configuration, "files": None}))
        shutil.rmtree(install, ignore_errors=True)
        env = _sourced_environment(build.prefix)
        steps = [
            ["cmake", "-S", source, "-B", build_folder, f"-DCMAKE_INSTALL_PREFIX={install}",
             "-DBUILD_TESTING=OFF", "-DCMAKE_BUILD_TYPE=Release",
             # The trees were built for Debian's python3; say so, rather than leave it to CMake's search.
             f"-DPYTHON_EXECUTABLE={DEBIAN_PYTHON}", f"-DPython3_EXECUTABLE={DEBIAN_PYTHON}",
             # <install>/local_setup.bash: colcon writes it for a workspace; plain CMake writes it only when asked.
             "-DAMENT_CMAKE_ENVIRONMENT_GENERATION=ON", *cmake_args],
            ["cmake", "--build", build_folder, "-j", str(jobs)],
            ["cmake", "--install", build_folder],
        ]
        log = work_dir / "build.log"
        with open(log, "w") as out:
            for step in steps:
                out.write(f"$ {' '.join(map(str, step))}\n")
                done = run(step, timeout, env=env)
                out.write(done.stdout + done.stderr)
                out.flush()
                if done.returncode != 0:
                    tail = "\n".join((done.stdout + done.stderr).splitlines()[-40:])
                    raise RuntimeError(f"{build.distro}: `{' '.join(map(str, step[:3]))} ...` failed "
                                       f"({done.returncode}); full log {log}:\n{tail}")
        stamp_file.write_text(json.dumps({"configuration": configuration, "files": files.hexdigest()}))
    return install


# ------------------------------------------------------------------------------------------------- cdik's node

def cdik_executable(name):
    """A cdik binary (cdik_node, cdik-operator, cdik-listener) of the build: $CDIK_NODE_EXE etc. (ctest passes
    them), else <build>/components/node/<name>. None when missing (not built yet)."""
    variable = {"cdik_node": "CDIK_NODE_EXE", "cdik-operator": "CDIK_OPERATOR_EXE",
                "cdik-listener": "CDIK_LISTENER_EXE"}.get(name)
    candidate = _env_path(variable, build_dir() / "components" / "node" / name) if variable else \
        build_dir() / "components" / "node" / name
    return candidate if candidate.is_file() and os.access(candidate, os.X_OK) else None


def require_cdik(name="cdik_node"):
    import pytest
    path = cdik_executable(name)
    if path is None:
        pytest.skip(f"{name} is not built (looked in {build_dir() / 'components' / 'node'}; set CDIK_NODE_EXE)")
    return path


# The topics cdik_node writes and reads with the default configuration (deploy/cdik.yaml, scene ur10e_box, one
# chain "arm") and their ROS types.
CDIK_TOPICS = {
    "/cdik/joint_command": "sensor_msgs/msg/JointState",
    "/cdik/status": "cdik_msgs/msg/Status",
    "/arm/target_pose": "geometry_msgs/msg/PoseStamped",
}


class CdikNode:
    """The real cdik_node on a domain, UDP only (`cdik_participant_udp`, the same transports as the default
    `cdik_participant` under its older name)."""

    def __init__(self, domain_id, log_dir, profile="cdik_participant_udp", extra_yaml="", prefix=()):
        self.exe = cdik_executable("cdik_node")
        self.prefix = [str(p) for p in prefix]  # as Ros2Env's
        if self.exe is None:
            raise FileNotFoundError("cdik_node is not built")
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.config = self.log_dir / "cdik.yaml"
        self.config.write_text(f"dds: {{domain_id: {int(domain_id)}, participant_profile: {profile}}}\n"
                               f"{extra_yaml}")
        self.child = None

    def start(self):
        # The caller's DDS settings (a FASTRTPS_DEFAULT_PROFILES_FILE, say) must not change the node's transports.
        env = {k: v for k, v in os.environ.items() if not re.match(r"^(FASTRTPS_|FASTDDS_|ROS_|RMW_)", k)}
        self.child = start_process([*self.prefix, self.exe, "--config", self.config], self.log_dir, "cdik_node",
                                   env=env)
        return self

    def output(self):
        return self.child.output() if self.child else ""

    def stop(self):
        return stop_process(self.child, timeout=10) if self.child else None

    def __enter__(self):
        return self.start()

    def __exit__(self, *_):
        self.stop()
