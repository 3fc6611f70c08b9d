"""cdik-view in headless Chromium: the page loads, the robot is drawn beside the box, and the tool moves.

cdik_node runs ur10e_box with `visual: {enabled: true}` on DDS domain 216 while cdik-operator circles the box;
cdik-view subscribes and serves the page; Debian's chromium (SwiftShader WebGL) opens it and photographs it
twice, 2.5 s apart. Checked:
  - the page loaded and is live: its text shows the node's state (TRACKING), the clearance and the cycle time
    from /cdik/status, and the viewer counts the browser as a client;
  - the robot is drawn: the viewer placed every link with a mesh (7 for the UR10e) from /tf, and each screenshot
    has a robot-coloured region (the viewer's steel blue) beside the grey box (the obstacles marker);
  - the markers are drawn: obstacles (box, pedestal), contacts and targets;
  - the tool moves: arm/tool0 moved between the shots by the viewer's own account, and the pictures differ
    inside the robot's region.
The screenshots are kept in $CDIK_VIEW_ARTIFACTS (ctest: build/tests-artifacts/viewer/), their paths printed.
"""
import json
import os
import shutil
import socket
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

HERE = Path(__file__).resolve().parent
SOURCE_DIR = Path(os.environ.get("CDIK_SOURCE_DIR", HERE.parents[2]))
sys.path.insert(0, str(SOURCE_DIR / "tests" / "interop"))
import scenario  # noqa: E402  (the interop suite's process helpers)
from scenario import Host, Processes, wait_for  # noqa: E402

from headless_chromium import HeadlessPage, find_chromium  # noqa: E402

DOMAIN = 216  # this test's own (the interop suite uses 214..219 sparingly: 216 and 217 are free)
VIEW_BIN = os.environ.get("CDIK_VIEW_BIN", "")
ARTIFACTS = Path(os.environ.get("CDIK_VIEW_ARTIFACTS", HERE / "artifacts"))
ROBOT_RGB = (75, 125, 190)  # cdik_viewer.robot_model.ROBOT_COLOUR
MIN_ROBOT_PIXELS = 5000     # the arm covers ~15000 px of the 1280 x 800 shot at the default camera
MIN_TOOL_MOVE_M = 0.02      # the operator circles the box at ~0.1 m/s: 2.5 s apart it moves ~0.2 m
SHOT_GAP_S = 2.5
WARM_UP_S = 20.0            # s for the 3D view to appear in the page once the panel shows the state


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def view_command():
    if VIEW_BIN and Path(VIEW_BIN).exists():
        return [VIEW_BIN]
    return [sys.executable, "-m", "cdik_viewer.view"]


def read_state(path):
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return {}


def robot_mask(png):
    """Pixels near the robot's colour (shading makes it lighter or darker, never grey like the box)."""
    rgb = np.asarray(Image.open(png).convert("RGB")).astype(int)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return (b - r > 45) & (b > 110) & (g > r)


def test_view_in_chromium(tmp_path):
    if not find_chromium():
        pytest.skip("no chromium (deploy/install-deps.sh installs Debian's)")
    if not scenario.NODE or not scenario.OPERATOR:
        pytest.skip("CDIK_NODE_EXE / CDIK_OPERATOR_EXE not given (run through ctest)")
    started = time.monotonic()
    port = free_port()
    state_file = tmp_path / "view-state.json"
    config = tmp_path / "cdik.yaml"
    config.write_text(f"dds: {{domain_id: {DOMAIN}}}\nvisual: {{enabled: true}}\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = ":".join([str(SOURCE_DIR / "components" / "viewer" / "python"),
                                  str(SOURCE_DIR / "components" / "recorder" / "python")] +
                                 ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    procs = Processes(tmp_path)
    page = None
    try:
        node = procs.start("node", [scenario.NODE, "--config", config], Host())
        view = procs.start("view", view_command() + ["--domain", DOMAIN, "--port", port, "--host", "127.0.0.1",
                                                     "--state-file", state_file], Host(env=env))
        operator = procs.start("operator", [scenario.OPERATOR, "--domain", DOMAIN, "--duration", 40], Host())
        wait_for(lambda: read_state(state_file).get("links_placed", 0) >= 7 and
                 read_state(state_file)["status"]["state"] == "TRACKING", 30,
                 "cdik-view to place the robot while the node tracks", [node, view, operator])
        url = read_state(state_file)["url"].replace("localhost", "127.0.0.1")

        page = HeadlessPage(url, log_path=tmp_path / "chromium.log")
        assert page.wait_for_text("TRACKING", 25), f"the page never showed the node's state:\n{page.text()[:2000]}"
        # The 3D view fades in after the panel (measured: 3 to 8 s on SwiftShader); the first shot is the first
        # one with the robot drawn, the second SHOT_GAP_S later.
        # Chromium's SwiftShader makes viser note "Software WebGL rendering detected": closed, it hides nothing.
        page.evaluate("document.querySelectorAll('[class*=Notification-closeButton]').forEach(b => b.click())")
        deadline = time.monotonic() + WARM_UP_S
        while True:
            first = page.screenshot(tmp_path / "view-1.png")
            first_state = read_state(state_file)
            if robot_mask(first).sum() >= MIN_ROBOT_PIXELS or time.monotonic() > deadline:
                break
            time.sleep(0.5)
        time.sleep(SHOT_GAP_S)
        shots = [first, page.screenshot(tmp_path / "view-2.png")]
        states = [first_state, read_state(state_file)]
        text = page.text()
    finally:
        if page is not None:
            page.close()
        procs.stop_all()

    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    kept = [shutil.copy(shot, ARTIFACTS / shot.name) for shot in shots]
    print(f"\nscreenshots kept: {' '.join(str(k) for k in kept)}")
    print(f"viewer state at the shots: {json.dumps({k: states[1][k] for k in ('links_placed', 'markers', 'clients')})}")

    # The page loaded and is live.
    for needle in ("TRACKING", "Clearance", "10.0 mm", "Cycle", "tool error", "min distance"):
        assert needle in text, f"{needle!r} not on the page:\n{text[:2000]}"
    assert all(s.get("clients", 0) >= 1 for s in states), states
    # The robot and the markers are drawn.
    for state in states:
        assert state["mesh_links"] == 7 and state["links_placed"] == 7, state
        assert state["markers"].get("obstacles", 0) >= 2, state["markers"]
        assert state["markers"].get("targets", 0) >= 2, state["markers"]
        assert state["markers_drawn"] >= 4, state
    masks = [robot_mask(shot) for shot in shots]
    for shot, mask in zip(shots, masks):
        assert mask.sum() >= MIN_ROBOT_PIXELS, f"{shot}: only {mask.sum()} robot-coloured pixels"
    # The tool moved, by the viewer's account and in the pictures (inside the robot's region).
    tool = [np.array(s["link_positions"]["arm/tool0"]) for s in states]
    moved = float(np.linalg.norm(tool[1] - tool[0]))
    assert moved >= MIN_TOOL_MOVE_M, f"arm/tool0 moved only {moved * 1e3:.1f} mm between the screenshots"
    pictures = [np.asarray(Image.open(s).convert("RGB")).astype(int) for s in shots]
    changed = np.abs(pictures[0] - pictures[1]).sum(axis=2) > 40
    robot_region = masks[0] | masks[1]
    assert (changed & robot_region).sum() >= 500, "the screenshots do not differ where the robot is"
    print(f"tool moved {moved * 1e3:.0f} mm; {int((changed & robot_region).sum())} robot pixels changed; "
          f"{time.monotonic() - started:.1f} s")
