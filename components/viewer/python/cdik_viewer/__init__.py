"""cdik-view: a live 3D view of cdik_node in the browser (viser), fed by the node's ROS 2 visual topics over DDS."""
