"""The tf tree as a tf2 listener keeps it: /tf_static and /tf composed into poses in the scene frame.

Why a small tree of our own: the viewer needs only "where is frame F in `world` now", for the robot links and the
markers' frames; tf2 itself is not on PyPI. Transforms are kept as 4 x 4 matrices per child frame (the latest of
each, static and dynamic alike, as tf2's buffer would answer a query for "now").
"""
import numpy as np


def quaternion_matrix(x, y, z, w):
    """The 3 x 3 rotation of a quaternion (normalised first: ROS senders need not send unit ones)."""
    norm = np.sqrt(x * x + y * y + z * z + w * w) or 1.0
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def matrix_wxyz(matrix):
    """(w, x, y, z) of a 4 x 4 (or 3 x 3) rotation, the order viser takes."""
    r = np.asarray(matrix)[:3, :3]
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0:
        s = 2.0 * np.sqrt(trace + 1.0)
        q = (0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s)
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * np.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = ((r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s)
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * np.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = ((r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s)
    else:
        s = 2.0 * np.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = ((r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s)
    return np.array(q)


def pose_matrix(position, orientation):
    """4 x 4 of a geometry_msgs Point/Vector3 and Quaternion."""
    out = np.eye(4)
    out[:3, :3] = quaternion_matrix(orientation.x, orientation.y, orientation.z, orientation.w)
    out[:3, 3] = (position.x, position.y, position.z)
    return out


def rpy_matrix(xyz, rpy):
    """4 x 4 of a URDF <origin xyz rpy> (fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll))."""
    roll, pitch, yaw = rpy
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    out = np.eye(4)
    out[:3, :3] = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                   [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                   [-sp, cp * sr, cp * cr]]
    out[:3, 3] = xyz
    return out


class FrameTree:
    """child frame -> (parent frame, X_parent_child), from every TFMessage seen; poses composed up to the root."""

    def __init__(self, root="world"):
        self.root = root
        self._edges = {}
        self.version = 0  # bumped on every update, so a view redraws only after a change

    def add(self, message):
        for transform in message.transforms:
            child = transform.child_frame_id.lstrip("/")
            parent = transform.header.frame_id.lstrip("/")
            t = transform.transform
            self._edges[child] = (parent, pose_matrix(t.translation, t.rotation))
        if message.transforms:
            self.version += 1

    def frames(self):
        return set(self._edges) | {self.root}

    def in_root(self, frame):
        """X_root,frame, or None while the chain from `frame` does not reach the root (a frame not yet seen)."""
        frame = (frame or self.root).lstrip("/")
        out = np.eye(4)
        seen = set()
        while frame != self.root:
            if frame not in self._edges or frame in seen:
                return None
            seen.add(frame)
            parent, transform = self._edges[frame]
            out = transform @ out
            frame = parent
        return out
