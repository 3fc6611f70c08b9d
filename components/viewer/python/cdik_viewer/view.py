"""cdik-view: the live 3D view of a cdik_node in the browser, from its ROS 2 visual topics over DDS.

    cdik-view [--domain N] [--port 8080] [--ros-distro jazzy|humble] [--state-file FILE] [--duration S]

A viser server (a web page with three.js, served from the venv's viser wheel: nothing else to install) shows the
robot of /robot_description placed by /tf_static + /tf, the /cdik/markers (obstacles, OctoMap voxels, contacts,
distances, targets) and a panel of /cdik/status with the clearance. Why a process of its own on DDS: it is one
more ROS 2 consumer, like RViz, so it never touches the node's loop and can be started and stopped at any time.
`--state-file` writes what is drawn (links placed, markers per namespace, link positions, browser clients) as
JSON twice a second, for tests and scripts that must know what a browser would show.
"""
import argparse
import json
import os
import signal
import socket
import sys
import time
from pathlib import Path

import viser

from .dds_inputs import VisualInputs
from .frames import FrameTree
from .marker_book import MarkerBook
from .marker_view import MarkerView
from .parameters import ClearanceSource
from .robot_view import RobotView
from .status_panel import StatusPanel, status_summary

MARKER_PERIOD_S = 0.1   # markers redrawn at most at 10 Hz (the browser gains nothing from the node's 30 Hz)
PANEL_PERIOD_S = 0.25
STATE_PERIOD_S = 0.5
CAMERA_POSITION = (1.55, -1.75, 0.75)   # ur10e_box's arm and box, from the front right, a little above
CAMERA_LOOK_AT = (0.0, -0.4, 0.05)


def parse_args(argv):
    parser = argparse.ArgumentParser(prog="cdik-view", description=__doc__.split("\n\n")[0])
    parser.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", "0")),
                        help="DDS domain of the node (default $ROS_DOMAIN_ID or 0)")
    parser.add_argument("--port", type=int, default=8080, help="HTTP and WebSocket port of the page")
    parser.add_argument("--host", default="0.0.0.0", help="address to listen on (default: all)")
    parser.add_argument("--ros-distro", choices=("jazzy", "humble"), default="jazzy",
                        help="the node's node.ros_distro: Humble's Marker layout differs under the same DDS name")
    parser.add_argument("--node", default="/cdik", help="the node's fully qualified name (for its clearance)")
    parser.add_argument("--rate", type=float, default=30.0, help="Hz at which the robot pose is refreshed")
    parser.add_argument("--state-file", type=Path, help="write what is drawn as JSON here, twice a second")
    parser.add_argument("--duration", type=float, default=0.0, help="s to run, 0: until SIGINT / SIGTERM")
    parser.add_argument("--idl", action="append", type=Path, help="IDL root(s) instead of the project's idl/")
    args = parser.parse_args(argv)
    if not 0 <= args.domain <= 232:
        parser.error("--domain must be in 0..232")
    return args


def page_url(host, port):
    shown = "localhost" if host in ("0.0.0.0", "::", "127.0.0.1") else host
    return f"http://{shown}:{port}/"


def make_server(host, port):
    server = viser.ViserServer(host=host, port=port, label="cdik", verbose=False)
    server.scene.set_up_direction("+z")
    server.initial_camera.position = CAMERA_POSITION
    server.initial_camera.look_at = CAMERA_LOOK_AT
    server.scene.configure_environment_map("warehouse", environment_intensity=0.6)
    server.scene.add_grid("/floor", width=3.0, height=3.0, cell_size=0.1, position=(0.0, -0.4, -0.8))
    return server


def write_state(path, state):
    """Atomically (rename), so a reader never sees half a file."""
    partial = path.with_suffix(path.suffix + ".partial")
    partial.write_text(json.dumps(state, indent=1))
    partial.replace(path)


class LiveView:
    """The loop's state: the DDS inputs, what they describe (tf tree, marker book, status) and the page."""

    def __init__(self, args):
        self.args = args
        self.inputs = VisualInputs(args.domain, args.ros_distro, args.idl)
        self.clearance = ClearanceSource(self.inputs, args.node)
        self.server = make_server(args.host, args.port)
        self.robot, self.frames, self.book = RobotView(self.server), FrameTree(), MarkerBook()
        self.markers, self.panel = MarkerView(self.server), StatusPanel(self.server)
        self.port = self.server.get_port()  # viser takes the next free port when the asked one is in use
        self.url = page_url(args.host, self.port)
        self.status, self.summary = None, status_summary(None, None)
        self.drawn_version, self.placed, self.drawn_markers, self.pose_updates = -1, 0, 0, 0

    def take_inputs(self, now):
        """Everything that arrived since the last call, into the model (nothing drawn yet)."""
        for message in self.inputs.take("description"):
            self.robot.set_description(message.data)
            self.drawn_version = -1
        for key in ("tf_static", "tf"):
            for message in self.inputs.take(key):
                self.frames.add(message)
        for message in self.inputs.take("markers"):
            self.book.apply(message, now)
        self.status = (self.inputs.take("status") or [self.status])[-1]
        self.summary = status_summary(self.status, self.clearance.poll(now))

    def draw_robot(self):
        if self.frames.version != self.drawn_version and self.robot.description is not None:
            self.placed = self.robot.update(self.frames)
            self.drawn_version = self.frames.version
            self.pose_updates += 1

    def draw_markers(self, now):
        self.book.expire(now)
        self.drawn_markers = self.markers.sync(self.book, self.frames)

    def state(self):
        """What a browser shows now, for --state-file."""
        return {"url": self.url, "domain": self.args.domain, "clients": len(self.server.get_clients()),
                "description": self.robot.description is not None, "links": len(self.robot.links),
                "mesh_links": self.robot.mesh_link_count(), "links_placed": self.placed,
                "pose_updates": self.pose_updates, "markers_drawn": self.drawn_markers,
                "markers": self.book.counts(), "link_positions": self.robot.positions(), "status": self.summary,
                "time": time.time()}


def run(args):
    view = LiveView(args)
    print(f"cdik-view: open {view.url} (DDS domain {args.domain}; from another machine "
          f"http://{socket.gethostname()}:{view.port}/)", flush=True)
    stopping = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stopping.append(True))
    started = time.monotonic()
    next_markers = next_panel = next_state = started
    period = 1.0 / max(args.rate, 1.0)
    while not stopping and (args.duration <= 0 or time.monotonic() - started < args.duration):
        now = time.monotonic()
        view.take_inputs(now)
        with view.server.atomic():  # one batch of scene updates per tick
            view.draw_robot()
            if now >= next_markers:
                view.draw_markers(now)
                next_markers = now + MARKER_PERIOD_S
            if now >= next_panel:
                view.panel.show(view.summary)
                next_panel = now + PANEL_PERIOD_S
        if args.state_file and now >= next_state:
            write_state(args.state_file, view.state())
            next_state = now + STATE_PERIOD_S
        time.sleep(max(0.0, period - (time.monotonic() - now)))
    view.server.stop()
    return 0


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
