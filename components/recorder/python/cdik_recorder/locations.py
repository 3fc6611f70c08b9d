"""Where the recorder finds the IDL contracts, in a source tree and in an install (share/cdik/idl)."""
import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


def default_idl_roots(ros_distro="jazzy"):
    """[idl root, overlays...]: $CDIK_IDL_DIR, else share/cdik/idl beside an installed package, else the source
    tree's idl/. For ros_distro humble, the Humble layouts of types that later distros changed under the same DDS
    name (components/ros_dds/idl: visualization_msgs/Marker) are laid over it where present."""
    explicit = os.environ.get("CDIK_IDL_DIR")
    candidates = [Path(explicit)] if explicit else [PACKAGE_DIR.parents[1] / "idl",   # share/cdik/python/..
                                                    PACKAGE_DIR.parents[3] / "idl"]   # components/recorder/python/..
    roots = [next((c for c in candidates if c.is_dir()), candidates[0])]
    if ros_distro == "humble":
        for overlay in (roots[0].parent / "idl_humble", PACKAGE_DIR.parents[3] / "components" / "ros_dds" / "idl"):
            if overlay.is_dir():
                roots.append(overlay)
                break
    return roots
