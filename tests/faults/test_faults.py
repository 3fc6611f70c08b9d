"""Faults injected while an operator streams (issue 15 point 1), against the real node and the project's tools:

- a second operator publishing poses beside the first: one publisher drives a chain (pose_ownership.hpp); the
  second's poses are refused ("second publisher") while the first streams, the pose-triggered loop keeps the
  first's 125 Hz (it once ran at 292 Hz on two operators' poses), and when the first stops the second takes over
  after input.operator_handover.
DDS domain 166.
"""
import json
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[0] / "interop"))
import scenario  # noqa: E402
from scenario import Host, Processes  # noqa: E402

DOMAIN_TWO_OPERATORS = 166


def test_a_second_operator_is_refused_until_the_first_falls_silent(tmp_path):
    scenario.require_executables()
    procs = Processes(tmp_path)
    config = tmp_path / "cdik.yaml"
    config.write_text(f"dds: {{domain_id: {DOMAIN_TWO_OPERATORS}}}\nloop: {{trigger: pose}}\n"
                      "input: {operator_handover: 0.25}\nstartup: {first_pose_wait: 0}\n")
    summary = tmp_path / "listener.json"
    try:
        node = procs.start("node", [scenario.NODE, "--config", config], Host())
        scenario.wait_for(lambda: "running; SIGINT or SIGTERM stops" in node.output(), 60, "the node", [node])
        listener = procs.start("listener", [scenario.LISTENER, "--domain", DOMAIN_TWO_OPERATORS, "--duration", "7",
                                            "--wait-first", "30", "--summary-json", summary], Host())
        first = procs.start("first", [scenario.OPERATOR, "--domain", DOMAIN_TWO_OPERATORS, "--duration", "4"], Host())
        scenario.wait_for(lambda: "-> TRACKING" in node.output(), 30, "TRACKING on the first operator", [node])
        time.sleep(0.5)
        second_started = time.monotonic()
        second = procs.start("second", [scenario.OPERATOR, "--domain", DOMAIN_TWO_OPERATORS, "--duration", "6",
                                        "--no-wait-command"], Host())
        assert first.wait(60) == 0, first.output()
        first_ended = time.monotonic()
        assert listener.wait(60) == 0, listener.output()
        second.wait(60)
    finally:
        procs.stop_all()
    result = json.loads(summary.read_text())
    log = node.output()
    refusals = [line for line in log.splitlines() if "rejected /arm/target_pose: second publisher: publisher" in line]
    assert refusals, f"the second operator's poses were not refused:\n{log}"
    rejections = "\n".join(result["rejections"])
    assert "/arm/target_pose: second publisher" in rejections, rejections
    # One pose stream drives the pose-triggered loop: not two (250 Hz), whatever the second sends.
    assert result["rate_hz"] <= 135.0, result
    # The first stops: the node holds, then follows the second.
    states = result["states"]
    assert "HOLDING" in states, states
    assert "TRACKING" in states[states.index("HOLDING"):], f"the second operator did not take over: {states}"
    print(f"refused: {refusals[0]}\nlistener {result['rate_hz']:.1f} Hz, states {states}; second started "
          f"{first_ended - second_started:.2f} s before the first's end")
