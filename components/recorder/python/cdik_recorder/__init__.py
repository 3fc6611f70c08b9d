"""cdik's recordings: DDS topics to MCAP files as rosbag2 writes them, and back (cdik-record, cdik-replay,
cdik-track-to-mcap). Types and schemas come from the project's IDL (idl/), so new topics need no code."""
__version__ = "0.1.0"
