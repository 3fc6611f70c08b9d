"""Draws the MarkerBook in the viser scene, one scene node per marker, under /markers/<ns>/<id>.

Why per marker and by revision: cdik's obstacles and OctoMap boxes stay put while its contacts and targets change
at the visual rate; a node is (re)made only when its marker's revision or its frame's pose changed, and removed
when the marker is gone. The marker types are drawn as RViz draws them: CUBE, SPHERE, CYLINDER; CUBE_LIST as
instanced boxes (one batched mesh, so tens of thousands of OctoMap voxels stay one draw call); SPHERE_LIST and
POINTS as a point cloud; ARROW (two points: from the obstacle to the link, as cdik's contacts) and LINE_STRIP /
LINE_LIST as segments; TEXT_VIEW_FACING as a label; MESH_RESOURCE and TRIANGLE_LIST as meshes.
"""
import sys

import numpy as np
import trimesh

from .frames import matrix_wxyz, pose_matrix
from .robot_model import mesh_path

ARROW, CUBE, SPHERE, CYLINDER, LINE_STRIP, LINE_LIST, CUBE_LIST, SPHERE_LIST, POINTS, TEXT, MESH, TRIANGLES = range(12)
MIN_SHAFT_RADIUS = 0.002  # m: cdik's 3 mm contact arrows would vanish at a whole-robot zoom
_UNIT_BOX = trimesh.creation.box(extents=(1.0, 1.0, 1.0))


def _rgb(colour):
    return tuple(int(round(255 * min(max(c, 0.0), 1.0))) for c in (colour.r, colour.g, colour.b))


def _opacity(colour):
    return None if colour.a >= 0.999 else max(colour.a, 0.05)


def _points(marker):
    return np.array([(p.x, p.y, p.z) for p in marker.points], dtype=np.float64).reshape(-1, 3)


def _point_colours(marker):
    """(N, 3) uint8: the per-point colours when given, else the marker's colour for all."""
    if marker.colors and len(marker.colors) == len(marker.points):
        return np.array([_rgb(c) for c in marker.colors], dtype=np.uint8)
    return np.tile(np.array(_rgb(marker.color), dtype=np.uint8), (len(marker.points), 1))


class MarkerView:
    def __init__(self, server, root="/markers"):
        self.scene = server.scene
        self.root = root
        self._nodes = {}  # (ns, id) -> (signature, handle)
        self._meshes = {}  # mesh_resource -> trimesh (None: unreadable)

    def sync(self, book, frames):
        """Brings the scene in line with the book; returns how many markers are drawn."""
        for key in [k for k in self._nodes if k not in book.entries]:
            self._nodes.pop(key)[1].remove()
        drawn = 0
        for key, entry in book.entries.items():
            frame = entry.marker.header.frame_id.lstrip("/") or frames.root
            X_frame = frames.in_root(frame)
            if X_frame is None:
                continue  # its frame is not known yet: drawn once tf has it, as RViz does
            signature = (entry.revision, None if frame == frames.root else X_frame.round(6).tobytes())
            old = self._nodes.get(key)
            if old is not None and old[0] == signature:
                drawn += 1
                continue
            if old is not None:
                old[1].remove()
                del self._nodes[key]
            handle = self._draw(f"{self.root}/{key[0] or '_'}/{key[1]}", entry.marker,
                                X_frame @ pose_matrix(entry.marker.pose.position, entry.marker.pose.orientation))
            if handle is not None:
                self._nodes[key] = (signature, handle)
                drawn += 1
        return drawn

    def _draw(self, name, marker, X):
        position, wxyz = X[:3, 3], matrix_wxyz(X)
        at = dict(position=position, wxyz=wxyz)
        colour, opacity = _rgb(marker.color), _opacity(marker.color)
        s = marker.scale
        kind = marker.type
        if kind == CUBE:
            return self.scene.add_box(name, color=colour, dimensions=(s.x, s.y, s.z), opacity=opacity, **at)
        if kind == SPHERE:
            return self.scene.add_icosphere(name, radius=0.5, color=colour, scale=(s.x, s.y, s.z), opacity=opacity,
                                            **at)
        if kind == CYLINDER:
            return self.scene.add_cylinder(name, radius=0.5, height=1.0, color=colour, scale=(s.x, s.y, s.z),
                                           opacity=opacity, **at)
        if kind == CUBE_LIST:
            points = _points(marker)
            if not len(points):
                return None
            return self.scene.add_batched_meshes_simple(
                name, _UNIT_BOX.vertices.astype(np.float32), _UNIT_BOX.faces.astype(np.uint32),
                batched_wxyzs=np.tile((1.0, 0.0, 0.0, 0.0), (len(points), 1)), batched_positions=points,
                batched_scales=np.tile((s.x, s.y, s.z), (len(points), 1)), batched_colors=_point_colours(marker),
                opacity=opacity, flat_shading=True, cast_shadow=False, receive_shadow=False, **at)
        if kind in (SPHERE_LIST, POINTS):
            points = _points(marker)
            if not len(points):
                return None
            return self.scene.add_point_cloud(name, points, _point_colours(marker), point_size=max(s.x, 1e-3),
                                              point_shape="circle" if kind == SPHERE_LIST else "square", **at)
        if kind == ARROW:
            return self._arrow(name, marker, at)
        if kind in (LINE_STRIP, LINE_LIST):
            points = _points(marker)
            if len(points) < 2:
                return None
            if kind == LINE_STRIP:
                ends = np.stack([points[:-1], points[1:]], axis=1)
            else:
                ends = points[: len(points) // 2 * 2].reshape(-1, 2, 3)
            return self.scene.add_line_segments(name, ends, colour, thickness=max(s.x, 1e-4), **at)
        if kind == TEXT:
            return self.scene.add_label(name, marker.text, font_size_mode="scene", font_scene_height=max(s.z, 0.01),
                                        anchor="bottom-center", position=position)
        if kind == MESH:
            mesh = self._mesh(marker.mesh_resource)
            if mesh is None:
                return None
            return self.scene.add_mesh_simple(name, mesh.vertices.astype(np.float32), mesh.faces.astype(np.uint32),
                                              color=colour, opacity=opacity, scale=(s.x, s.y, s.z), **at)
        if kind == TRIANGLES:
            points = _points(marker)
            if len(points) < 3:
                return None
            faces = np.arange(len(points) // 3 * 3, dtype=np.uint32).reshape(-1, 3)
            return self.scene.add_mesh_simple(name, points.astype(np.float32), faces, color=colour, opacity=opacity,
                                              side="double", scale=(s.x, s.y, s.z), **at)
        return None

    def _arrow(self, name, marker, at):
        s = marker.scale
        if len(marker.points) >= 2:
            ends = _points(marker)[:2].reshape(1, 2, 3)  # start, end: scale x shaft, y head diameter, z head length
            length = float(np.linalg.norm(ends[0, 1] - ends[0, 0]))
            shaft, head, head_length = s.x / 2, s.y / 2, s.z if s.z > 0 else 0.3 * length
            shaft, head = max(shaft, MIN_SHAFT_RADIUS), max(head, 2 * MIN_SHAFT_RADIUS)
        else:
            ends = np.array([[[0.0, 0.0, 0.0], [s.x, 0.0, 0.0]]])  # along the pose's x: length x, width y, height z
            shaft, head, head_length = s.y / 4, s.y / 2, 0.23 * s.x
        return self.scene.add_arrows(name, ends, _rgb(marker.color), shaft_radius=max(shaft, 1e-4),
                                     head_radius=max(head, 2e-4), head_length=max(head_length, 1e-4), **at)

    def _mesh(self, uri):
        if uri not in self._meshes:
            path = mesh_path(uri)
            if path is None or not path.is_file():
                print(f"cdik-view: marker mesh {uri!r} is not a local file; skipped", file=sys.stderr)
                self._meshes[uri] = None
            else:
                self._meshes[uri] = trimesh.load(str(path), force="mesh")
        return self._meshes[uri]
