"""The status panel: what a teleoperator watches beside the 3D view, from /cdik/status and the clearance.

Why these fields: the node's state (is it moving the robot), how far the tool is from the operator's target, the
smallest obstacle distance against the clearance rho0 (the constraint the node keeps), and the cycle time (does
it keep its 125 Hz). One markdown block, rewritten a few times a second (a human reads it, no faster is useful).
"""
STATES = {0: "STARTING", 1: "TRACKING", 2: "HOLDING", 3: "FAULT", 4: "STOPPED"}


def _mm(metres):
    return "–" if metres is None else f"{metres * 1e3:.1f} mm"


def status_summary(status, clearance):
    """The panel's fields as a dict (also the state report's `status`); status None: nothing received yet."""
    if status is None:
        return {"state": "no /cdik/status yet", "clearance_m": clearance}
    chains = list(status.chains)
    return {
        "state": STATES.get(status.state, str(status.state)),
        "clearance_m": clearance,
        "cycle_time_us": status.cycle_time_us, "ik_time_us": status.ik_time_us, "cds_time_us": status.cds_time_us,
        "cycle_count": status.cycle_count, "hold_reason": status.hold_reason,
        "chains": [{"chain": c.chain, "tool_error_m": c.position_error_m, "tool_error_rad": c.orientation_error_rad,
                    "min_distance_m": c.min_distance, "closest_pair": c.closest_pair, "condition": c.condition,
                    "contacts": c.contact_count} for c in chains],
    }


def status_markdown(summary):
    lines = [f"**State** {summary['state']}" + (f" ({summary['hold_reason']})" if summary.get("hold_reason") else ""),
             "", f"**Clearance** ρ0 {_mm(summary.get('clearance_m'))}"]
    for chain in summary.get("chains", []):
        below = summary.get("clearance_m") is not None and chain["min_distance_m"] < summary["clearance_m"] - 5e-4
        lines += ["", f"**{chain['chain']}** {chain['condition']}",
                  f"- tool error {_mm(chain['tool_error_m'])}, {chain['tool_error_rad'] * 57.29578:.2f}°",
                  f"- min distance {_mm(chain['min_distance_m'])}{' ⚠' if below else ''}",
                  f"- closest {chain['closest_pair'] or '–'} ({chain['contacts']} contacts)"]
    if "cycle_time_us" in summary:
        lines += ["", f"**Cycle** {summary['cycle_time_us']:.0f} µs (IK {summary['ik_time_us']:.0f}, "
                      f"distances {summary['cds_time_us']:.0f}), #{summary['cycle_count']}"]
    return "\n".join(lines)


class StatusPanel:
    def __init__(self, server):
        self._block = server.gui.add_markdown(status_markdown(status_summary(None, None)))
        self._shown = None

    def show(self, summary):
        text = status_markdown(summary)
        if text != self._shown:
            self._block.content = text
            self._shown = text
