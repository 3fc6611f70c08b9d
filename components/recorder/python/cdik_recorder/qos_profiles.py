"""QoS as rosbag2 records it (the `offered_qos_profiles` channel metadata) and as the recorder asks for it.

The metadata is rosbag2's YAML list of the publishers' offered profiles, one per publisher seen on the topic. The
numeric form (rmw enum values; durations as {sec, nsec}, infinity as rmw's RMW_DURATION_INFINITE) is written
because it is the form every rosbag2 reads from a bare .mcap file: rosbag2_storage_mcap reports metadata
version 2 for a file without a metadata.yaml, and rosbag2_storage's qos.cpp decodes versions up to 8 as
integers (Jazzy's string form is only for bags of version 9 with their metadata.yaml). History is not
announced by DDS discovery: like rosbag2 it is recorded as unknown (3), depth 0, unless the publisher announced it.

The reader's request adapts to the offers as rosbag2's Rosbag2QoS::adapt_request_to_offers does: RELIABLE only
when every publisher offers it, TRANSIENT_LOCAL only when every one does (so latched maps and
/robot_description are received), no deadline or liveliness asked (compatible with any offer). Replay offers
the recorded profile (adapt_offer_to_recorded_offers: the first, when all publishers agree on the policies that
matter for matching; else ROS 2's default).
"""
from cyclonedds.core import Policy, Qos
from cyclonedds.util import duration
import yaml

INFINITE_NS = 0x7FFFFFFFFFFFFFFF
RMW_INFINITE = {"sec": 9223372036, "nsec": 854775807}  # RMW_DURATION_INFINITE as rmw_time_t
# rmw_qos_*_policy_t values.
HISTORY = {"system_default": 0, "keep_last": 1, "keep_all": 2, "unknown": 3}
RELIABILITY = {"system_default": 0, "reliable": 1, "best_effort": 2, "unknown": 3}
DURABILITY = {"system_default": 0, "transient_local": 1, "volatile": 2, "unknown": 3}
LIVELINESS = {"system_default": 0, "automatic": 1, "manual_by_topic": 3, "unknown": 4}
READER_DEPTH = 1000  # deep enough that a Python recorder that falls behind for a moment loses nothing


def _rmw_time(nanoseconds):
    if nanoseconds is None or nanoseconds >= INFINITE_NS:
        return dict(RMW_INFINITE)
    return {"sec": nanoseconds // 1_000_000_000, "nsec": nanoseconds % 1_000_000_000}


def _nanoseconds(rmw_time):
    if rmw_time is None or (rmw_time["sec"], rmw_time["nsec"]) == (RMW_INFINITE["sec"], RMW_INFINITE["nsec"]):
        return None
    # Foxy-era "infinities" (rosbag2 qos.cpp translates them too).
    if (rmw_time["sec"], rmw_time["nsec"]) in ((0x7FFFFFFF, 0xFFFFFFFF), (0x7FFFFFFF, 0x7FFFFFFF)):
        return None
    total = int(rmw_time["sec"]) * 1_000_000_000 + int(rmw_time["nsec"])
    return None if total >= INFINITE_NS else total


def _kind(policy):
    """Policy.Durability.TransientLocal -> "TransientLocal" (None for an absent policy)."""
    return None if policy is None else type(policy).__name__.split(".")[-1]


def profile_from_qos(qos):
    """A discovered endpoint's Cyclone Qos -> one rosbag2 profile (dict, numeric form)."""
    policies = {p.__scope__: p for p in qos}
    reliability = policies.get("Reliability")
    durability = policies.get("Durability")
    history = policies.get("History")
    deadline = policies.get("Deadline")
    lifespan = policies.get("Lifespan")
    liveliness = policies.get("Liveliness")
    reliable = _kind(reliability) == "Reliable"
    profile = {
        "history": 3, "depth": 0,
        "reliability": RELIABILITY["reliable"] if reliable else RELIABILITY["best_effort"],
        "durability": (DURABILITY["transient_local"]
                       if _kind(durability) in ("TransientLocal", "Transient", "Persistent")
                       else DURABILITY["volatile"]),
        "deadline": _rmw_time(deadline.deadline if deadline is not None else None),
        "lifespan": _rmw_time(lifespan.lifespan if lifespan is not None else None),
        "liveliness": (LIVELINESS["manual_by_topic"]
                       if _kind(liveliness) == "ManualByTopic"
                       else LIVELINESS["automatic"]),
        "liveliness_lease_duration": _rmw_time(liveliness.lease_duration if liveliness is not None else None),
        "avoid_ros_namespace_conventions": False,
    }
    if history is not None:
        if _kind(history) == "KeepAll":
            profile["history"], profile["depth"] = HISTORY["keep_all"], 0
        else:
            profile["history"], profile["depth"] = HISTORY["keep_last"], int(history.depth)
    return profile


def profiles_yaml(profiles):
    """The offered_qos_profiles string: a YAML list, keys in rmw_qos_profile_t's order (as rosbag2 dumps it)."""
    return yaml.safe_dump(list(profiles), sort_keys=False, default_flow_style=False)


def parse_profiles(text):
    """offered_qos_profiles -> list of profile dicts (numeric; Jazzy's string form is accepted too)."""
    if not text:
        return []
    loaded = yaml.safe_load(text) or []
    profiles = []
    for entry in loaded:
        profile = dict(entry)
        for key, table in (("history", HISTORY), ("reliability", RELIABILITY), ("durability", DURABILITY),
                           ("liveliness", LIVELINESS)):
            if isinstance(profile.get(key), str):
                profile[key] = table.get(profile[key], table["unknown"])
        profiles.append(profile)
    return profiles


def _xcdr1(*policies):
    return Qos(*policies, Policy.DataRepresentation(use_cdrv0_representation=True))


def reader_qos(profiles):
    """What the recorder's reader asks for, given the offers of the publishers seen so far."""
    reliable = bool(profiles) and all(p["reliability"] == RELIABILITY["reliable"] for p in profiles)
    latched = bool(profiles) and all(p["durability"] == DURABILITY["transient_local"] for p in profiles)
    return _xcdr1(Policy.Reliability.Reliable(duration(seconds=1)) if reliable else Policy.Reliability.BestEffort,
                  Policy.Durability.TransientLocal if latched else Policy.Durability.Volatile,
                  Policy.History.KeepLast(READER_DEPTH))


def _matching_policies(profile):
    return (profile["reliability"], profile["durability"], _nanoseconds(profile["deadline"]), profile["liveliness"],
            _nanoseconds(profile["liveliness_lease_duration"]))


def replay_profile(profiles):
    """The profile a replay offers: the recorded one when every publisher agreed (history then ROS 2's default
    KEEP_LAST 10, or the announced depth), else ROS 2's default profile."""
    default = {"history": 1, "depth": 10, "reliability": 1, "durability": 2, "deadline": RMW_INFINITE,
               "lifespan": RMW_INFINITE, "liveliness": 1, "liveliness_lease_duration": RMW_INFINITE}
    if not profiles or any(_matching_policies(p) != _matching_policies(profiles[0]) for p in profiles):
        return default
    chosen = dict(profiles[0])
    if chosen["history"] not in (HISTORY["keep_last"], HISTORY["keep_all"]) or (
            chosen["history"] == HISTORY["keep_last"] and chosen["depth"] <= 0):
        chosen["history"], chosen["depth"] = HISTORY["keep_last"], 10
    return chosen


def writer_qos(profile):
    """A replay writer's Cyclone Qos offering `profile`."""
    policies = [
        Policy.Reliability.Reliable(duration(seconds=1)) if profile["reliability"] == RELIABILITY["reliable"]
        else Policy.Reliability.BestEffort,
        Policy.Durability.TransientLocal if profile["durability"] == DURABILITY["transient_local"]
        else Policy.Durability.Volatile,
        Policy.History.KeepAll if profile["history"] == HISTORY["keep_all"]
        else Policy.History.KeepLast(max(1, int(profile["depth"]))),
    ]
    deadline = _nanoseconds(profile.get("deadline"))
    if deadline is not None:
        policies.append(Policy.Deadline(deadline))
    lifespan = _nanoseconds(profile.get("lifespan"))
    if lifespan is not None:
        policies.append(Policy.Lifespan(lifespan))
    lease = _nanoseconds(profile.get("liveliness_lease_duration"))
    if profile.get("liveliness") == LIVELINESS["manual_by_topic"]:
        policies.append(Policy.Liveliness.ManualByTopic(lease if lease is not None else INFINITE_NS))
    elif lease is not None:
        policies.append(Policy.Liveliness.Automatic(lease))
    return _xcdr1(*policies)
