"""Process helpers shared by the node's multi-process pytest files: a child with its output in files, a pytest
fixture that starts children and stops whatever still runs (by its own pid), waiting for a line of output, and
a minimal node config on a given DDS domain.
"""
import signal
import subprocess
import time


class Process:
    """A child process with its output in files (stdin optionally a pipe, for clients that wait for "go")."""

    def __init__(self, name, args, directory, stdin=None):
        self.name = name
        self.stdout_path = directory / f"{name}.stdout"
        self.stderr_path = directory / f"{name}.stderr"
        self._stdout = open(self.stdout_path, "w")
        self._stderr = open(self.stderr_path, "w")
        self.popen = subprocess.Popen(args, stdout=self._stdout, stderr=self._stderr, stdin=stdin)

    def output(self):
        # The child writes the files itself; ours are only its inherited descriptors.
        return self.stdout_path.read_text() + self.stderr_path.read_text()

    def wait(self, timeout):
        try:
            return self.popen.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.popen.kill()
            self.popen.wait()
            raise AssertionError(f"{self.name} did not finish within {timeout} s:\n{self.output()}")

    def signal(self, number):
        self.popen.send_signal(number)

    def stop(self):
        if self.popen.poll() is None:
            self.popen.send_signal(signal.SIGTERM)
            try:
                self.popen.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.popen.kill()
                self.popen.wait()
        if self.popen.stdin:
            self.popen.stdin.close()
        self._stdout.close()
        self._stderr.close()


def process_runner(directory, domain):
    """A generator for a pytest fixture: yields start(name, args, **kwargs) with .dir and .domain set; stops every
    process it started when resumed."""
    started = []

    def start(name, args, **kwargs):
        process = Process(name, [str(a) for a in args], directory, **kwargs)
        started.append(process)
        return process

    start.dir = directory
    start.domain = domain
    yield start
    for process in started:
        process.stop()


def wait_for_text(process, text, timeout):
    """Polls the process's output until `text` appears (a condition, not a fixed wait)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if text in process.output():
            return
        if process.popen.poll() is not None:
            break
        time.sleep(0.02)
    raise AssertionError(f"'{text}' not seen from {process.name} within {timeout} s:\n{process.output()}")


def finish(process, timeout=40):
    code = process.wait(timeout)
    assert code == 0, f"{process.name} exited with {code}:\n{process.output()}"


def write_config(directory, domain, extra=""):
    path = directory / "cdik.yaml"
    path.write_text(f"dds: {{domain_id: {domain}}}\nlogging: {{level: info}}\n{extra}")
    return path
