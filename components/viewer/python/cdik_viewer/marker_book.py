"""The markers of visualization_msgs/MarkerArray kept as RViz's MarkerArray display keeps them.

Why a book apart from the drawing: ADD (modify), DELETE and DELETEALL decide what exists, and only what changed
is redrawn. cdik refreshes each namespace by a DELETEALL of it followed by its markers, so a marker re-sent
unchanged (the obstacles every 2 s, up to 20000 OctoMap boxes) keeps its revision and is not drawn again.
DELETEALL with an empty namespace clears every namespace (RViz before Iron cleared all in any case).
"""
import time
from dataclasses import dataclass

ADD, DELETE, DELETEALL = 0, 2, 3


def _content(marker):
    """What a drawing depends on: everything but the stamp and the bookkeeping fields."""
    return (marker.header.frame_id, marker.type, marker.pose, marker.scale, marker.color, marker.points,
            marker.colors, marker.text, marker.mesh_resource)


@dataclass
class Entry:
    marker: object
    revision: int      # changes whenever the marker's content changes
    expires: float     # time.monotonic() after which it is gone (inf: lifetime 0, forever)


class MarkerBook:
    """(ns, id) -> Entry, updated by whole MarkerArray messages."""

    def __init__(self):
        self.entries = {}
        self._revision = 0

    def apply(self, marker_array, now=None):
        now = time.monotonic() if now is None else now
        cleared = {}
        for marker in marker_array.markers:
            key = (marker.ns, marker.id)
            if marker.action == DELETEALL:
                doomed = [k for k in self.entries if not marker.ns or k[0] == marker.ns]
                for k in doomed:
                    cleared[k] = self.entries.pop(k)
            elif marker.action == DELETE:
                self.entries.pop(key, None)
            elif marker.action == ADD or marker.action == 1:  # 1: MODIFY, the deprecated alias of ADD
                previous = self.entries.get(key) or cleared.get(key)
                lifetime = marker.lifetime.sec + marker.lifetime.nanosec * 1e-9
                expires = now + lifetime if lifetime > 0 else float("inf")
                if previous is not None and _content(previous.marker) == _content(marker):
                    revision = previous.revision
                else:
                    self._revision += 1
                    revision = self._revision
                self.entries[key] = Entry(marker, revision, expires)

    def expire(self, now=None):
        now = time.monotonic() if now is None else now
        for key in [k for k, e in self.entries.items() if e.expires < now]:
            del self.entries[key]

    def counts(self):
        """{namespace: number of markers}, for the state report."""
        out = {}
        for ns, _ in self.entries:
            out[ns] = out.get(ns, 0) + 1
        return out
