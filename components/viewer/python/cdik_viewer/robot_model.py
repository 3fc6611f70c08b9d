"""The robot of /robot_description: each link's visual meshes, loaded from the URDF's file:// STL files.

Why only what RViz's RobotModel uses: a link's <visual> elements (origin, mesh filename and scale, or a box,
cylinder or sphere, and a colour) are all that is drawn; joints are not needed since tf gives each link's pose.
cdik's URDF names every mesh as a file:// URI of an existing file (README "Visual topics"), so no ROS package path
is resolved; a package:// or missing file is reported and skipped rather than guessed.
"""
import sys
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import unquote, urlparse

import numpy as np
import trimesh

from .frames import rpy_matrix

ROBOT_COLOUR = (75, 125, 190)  # steel blue (apart from the grey obstacles), for visuals without a material colour


@dataclass
class LinkVisual:
    """One <visual> of a link: its triangles in the link frame (origin and scale applied) and colour."""
    link: str
    vertices: np.ndarray   # (V, 3) float32, link frame
    faces: np.ndarray      # (F, 3) uint32
    colour: tuple


def mesh_path(uri):
    """The local path of a mesh URI (file:// or a plain path); None for what cannot be read locally."""
    parsed = urlparse(uri)
    if parsed.scheme in ("", "file"):
        return Path(unquote(parsed.path if parsed.scheme else uri))
    return None


def _floats(text, default):
    return [float(v) for v in text.split()] if text else list(default)


def _geometry_mesh(geometry):
    """A trimesh of a <geometry> element (None when it has no shape this viewer knows)."""
    mesh = geometry.find("mesh")
    if mesh is not None:
        path = mesh_path(mesh.get("filename", ""))
        if path is None or not path.is_file():
            print(f"cdik-view: mesh {mesh.get('filename')!r} is not a local file; skipped", file=sys.stderr)
            return None
        loaded = trimesh.load(str(path), force="mesh")
        loaded.apply_scale(_floats(mesh.get("scale"), (1, 1, 1)))
        return loaded
    box = geometry.find("box")
    if box is not None:
        return trimesh.creation.box(extents=_floats(box.get("size"), (0, 0, 0)))
    cylinder = geometry.find("cylinder")
    if cylinder is not None:
        return trimesh.creation.cylinder(radius=float(cylinder.get("radius")), height=float(cylinder.get("length")))
    sphere = geometry.find("sphere")
    if sphere is not None:
        return trimesh.creation.icosphere(subdivisions=2, radius=float(sphere.get("radius")))
    return None


def _colour(visual, materials):
    """The visual's material colour (inline or a named top-level material), 0..255 RGB."""
    material = visual.find("material")
    if material is None:
        return ROBOT_COLOUR
    colour = material.find("color")
    if colour is None:
        colour = materials.get(material.get("name"))
    if colour is None:
        return ROBOT_COLOUR
    rgba = _floats(colour.get("rgba"), (0.6, 0.65, 0.75, 1))
    return tuple(int(round(255 * min(max(c, 0.0), 1.0))) for c in rgba[:3])


def load_visuals(urdf_text):
    """[LinkVisual] of every link of a URDF string, in the URDF's order."""
    robot = ElementTree.fromstring(urdf_text)
    materials = {m.get("name"): m.find("color") for m in robot.findall("material") if m.find("color") is not None}
    visuals = []
    for link in robot.findall("link"):
        for visual in link.findall("visual"):
            geometry = visual.find("geometry")
            mesh = _geometry_mesh(geometry) if geometry is not None else None
            if mesh is None:
                continue
            origin = visual.find("origin")
            if origin is not None:
                mesh.apply_transform(rpy_matrix(_floats(origin.get("xyz"), (0, 0, 0)),
                                                _floats(origin.get("rpy"), (0, 0, 0))))
            visuals.append(LinkVisual(link.get("name"), np.asarray(mesh.vertices, dtype=np.float32),
                                      np.asarray(mesh.faces, dtype=np.uint32), _colour(visual, materials)))
    return visuals
