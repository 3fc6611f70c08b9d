"""The viewer's model without DDS or a browser: tf composition, the marker book's ADD / DELETE / DELETEALL
semantics (and that an unchanged marker keeps its revision, so it is not redrawn), and the URDF's visuals.

Messages are the Cyclone types the viewer itself reads with (cdik_recorder's, built from idl/).
"""
import math
import os
import sys
from pathlib import Path

import numpy as np
import trimesh

HERE = Path(__file__).resolve().parent
SOURCE_DIR = Path(os.environ.get("CDIK_SOURCE_DIR", HERE.parents[2]))
for path in (SOURCE_DIR / "components" / "viewer" / "python", SOURCE_DIR / "components" / "recorder" / "python"):
    sys.path.insert(0, str(path))

from cdik_recorder.dds_types import DdsTypes  # noqa: E402
from cdik_recorder.idl_model import TypeRegistry  # noqa: E402
from cdik_recorder.locations import default_idl_roots  # noqa: E402
from cdik_viewer.frames import FrameTree, matrix_wxyz, quaternion_matrix  # noqa: E402
from cdik_viewer.marker_book import ADD, DELETE, DELETEALL, MarkerBook  # noqa: E402
from cdik_viewer.robot_model import load_visuals  # noqa: E402

TYPES = DdsTypes(TypeRegistry.load(*default_idl_roots("jazzy")))
TFMessage = TYPES.for_ros_name("tf2_msgs/msg/TFMessage")
TransformStamped = TYPES.for_ros_name("geometry_msgs/msg/TransformStamped")
Marker = TYPES.for_ros_name("visualization_msgs/msg/Marker")
MarkerArray = TYPES.for_ros_name("visualization_msgs/msg/MarkerArray")


def transform(parent, child, xyz, yaw=0.0):
    t = TransformStamped(child_frame_id=child)
    t.header.frame_id = parent
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = xyz
    t.transform.rotation.z, t.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return t


def test_frames_compose_static_and_dynamic_from_the_root():
    tree = FrameTree()
    tree.add(TFMessage(transforms=[transform("world", "arm/base_link", (1, 0, 0), math.pi / 2)]))
    assert tree.in_root("arm/tool0") is None  # not yet known
    tree.add(TFMessage(transforms=[transform("arm/base_link", "arm/tool0", (1, 0, 0))]))
    np.testing.assert_allclose(tree.in_root("arm/tool0")[:3, 3], (1, 1, 0), atol=1e-12)
    tree.add(TFMessage(transforms=[transform("arm/base_link", "arm/tool0", (2, 0, 0))]))  # the latest wins
    np.testing.assert_allclose(tree.in_root("arm/tool0")[:3, 3], (1, 2, 0), atol=1e-12)
    np.testing.assert_allclose(tree.in_root("world"), np.eye(4))


def test_wxyz_round_trips_rotations():
    for q in [(0, 0, 0, 1), (0.5, 0.5, 0.5, 0.5), (0.7071067811865476, 0, 0, 0.7071067811865476), (0, 0, 1, 0)]:
        w, x, y, z = matrix_wxyz(quaternion_matrix(*q))
        np.testing.assert_allclose(quaternion_matrix(x, y, z, w), quaternion_matrix(*q), atol=1e-12)


def marker(ns, marker_id, action=ADD, x=0.0):
    m = Marker(ns=ns, id=marker_id, type=1, action=action)
    m.header.frame_id = "world"
    m.pose.position.x = x
    m.pose.orientation.w = 1.0
    return m


def test_deleteall_clears_its_namespace_and_unchanged_markers_keep_their_revision():
    book = MarkerBook()
    book.apply(MarkerArray(markers=[marker("obstacles", 0), marker("contacts", 0), marker("contacts", 1)]))
    revision = book.entries[("obstacles", 0)].revision
    # cdik's refresh: DELETEALL of the namespace, then its markers again (one moved, one gone).
    book.apply(MarkerArray(markers=[marker("contacts", 0, DELETEALL), marker("contacts", 0, x=0.5)]))
    assert book.counts() == {"obstacles": 1, "contacts": 1}
    book.apply(MarkerArray(markers=[marker("obstacles", 0, DELETEALL), marker("obstacles", 0)]))
    assert book.entries[("obstacles", 0)].revision == revision  # same content: not redrawn
    book.apply(MarkerArray(markers=[marker("contacts", 0, DELETE)]))
    assert book.counts() == {"obstacles": 1}
    book.apply(MarkerArray(markers=[marker("", 0, DELETEALL)]))  # no namespace: everything
    assert book.counts() == {}


def test_urdf_visuals_load_meshes_and_primitives_in_the_link_frame(tmp_path):
    stl = tmp_path / "part.stl"
    trimesh.creation.box(extents=(0.2, 0.2, 0.2)).export(stl)
    urdf = f"""<robot name="r">
      <link name="world"/>
      <link name="arm/a"><visual><origin xyz="0 0 1" rpy="0 0 0"/>
        <geometry><mesh filename="file://{stl}"/></geometry></visual></link>
      <link name="arm/b"><visual><geometry><cylinder radius="0.1" length="0.5"/></geometry>
        <material name="red"><color rgba="1 0 0 1"/></material></visual></link>
      <link name="arm/c"><visual><geometry><mesh filename="package://missing/x.stl"/></geometry></visual></link>
    </robot>"""
    visuals = load_visuals(urdf)
    assert [v.link for v in visuals] == ["arm/a", "arm/b"]  # package:// is reported and skipped
    np.testing.assert_allclose(visuals[0].vertices[:, 2].min(), 0.9, atol=1e-6)  # the origin applied
    assert visuals[1].colour == (255, 0, 0)


def test_every_marker_type_draws_in_a_viser_scene(tmp_path):
    """Each Marker type RViz draws makes one scene node (no browser: viser keeps the scene server-side)."""
    import viser
    from cdik_viewer.marker_view import MarkerView

    stl = tmp_path / "part.stl"
    trimesh.creation.box(extents=(0.1, 0.1, 0.1)).export(stl)
    Point = TYPES.for_ros_name("geometry_msgs/msg/Point")
    ColorRGBA = TYPES.for_ros_name("std_msgs/msg/ColorRGBA")
    markers = []
    for kind in range(12):
        m = marker("all", kind)
        m.type = kind
        m.scale.x = m.scale.y = m.scale.z = 0.05
        m.color = ColorRGBA(r=0.2, g=0.4, b=0.9, a=0.8)
        m.points = [Point(x=0.1 * i, y=0.0, z=0.05 * (i % 2)) for i in range(6)]
        m.colors = [ColorRGBA(r=1.0, g=0.0, b=0.0, a=1.0)] * 6 if kind == 6 else []
        m.text = "10.0 mm"
        m.mesh_resource = f"file://{stl}"
        markers.append(m)
    book = MarkerBook()
    book.apply(MarkerArray(markers=markers))
    server = viser.ViserServer(host="127.0.0.1", port=18123, verbose=False)
    try:
        view = MarkerView(server)
        tree = FrameTree()
        assert view.sync(book, tree) == 12
        assert view.sync(book, tree) == 12  # unchanged: nothing redrawn, all still there
        book.apply(MarkerArray(markers=[marker("all", 0, DELETEALL)]))
        assert view.sync(book, tree) == 0
    finally:
        server.stop()
