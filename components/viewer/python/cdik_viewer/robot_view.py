"""The robot in the viser scene: one scene frame per URDF link, placed by tf, with the link's meshes under it.

Why frames per link rather than a URDF loader: cdik's tf already gives every link frame (the node computes them
from the URDF, to 1e-9 of its forward kinematics), so the view only moves frames, as RViz's RobotModel does with
its tf, and the meshes (uploaded to the browser once per description) never change.
"""
import xml.etree.ElementTree as ElementTree

from .frames import matrix_wxyz
from .robot_model import load_visuals


def _node_name(link):
    """A scene-node name for a link: viser nests names at "/", and cdik's links are "<chain>/<link>"."""
    return "/robot/" + link.replace("/", "__")


class RobotView:
    def __init__(self, server):
        self.server = server
        self.links = []       # every link of the description, meshes or not
        self._frames = {}     # link -> frame handle (links with meshes)
        self._placed = {}     # link -> world position, for the state report
        self.description = None

    def set_description(self, urdf_text):
        """(Re)builds the robot for a new /robot_description; the same text again changes nothing."""
        if urdf_text == self.description:
            return
        for handle in self._frames.values():
            handle.remove()
        self._frames.clear()
        self._placed.clear()
        self.links = [link.get("name") for link in ElementTree.fromstring(urdf_text).findall("link")]
        for index, visual in enumerate(load_visuals(urdf_text)):
            frame = self._frames.get(visual.link)
            if frame is None:
                frame = self.server.scene.add_frame(_node_name(visual.link), show_axes=False, visible=False)
                self._frames[visual.link] = frame
            self.server.scene.add_mesh_simple(f"{_node_name(visual.link)}/visual_{index}", visual.vertices,
                                              visual.faces, color=visual.colour, flat_shading=False)
        self.description = urdf_text

    def update(self, frames):
        """Places every link tf knows; returns how many links with meshes are placed."""
        placed = 0
        for link in self.links:
            X = frames.in_root(link)
            if X is None:
                continue
            self._placed[link] = X[:3, 3].copy()
            handle = self._frames.get(link)
            if handle is None:
                continue
            handle.position = X[:3, 3]
            handle.wxyz = matrix_wxyz(X)
            if not handle.visible:
                handle.visible = True  # hidden until tf first places it, not drawn at the origin meanwhile
            placed += 1
        return placed

    def mesh_link_count(self):
        return len(self._frames)

    def positions(self):
        """{link: [x, y, z]} in the scene frame, of the links placed so far."""
        return {link: [round(float(v), 6) for v in xyz] for link, xyz in self._placed.items()}
