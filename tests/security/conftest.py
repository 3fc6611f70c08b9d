"""A case that skipped (no ../shared XSDs, no fast-discovery-server) ends with exit 77, which ctest reports as
skipped (SKIP_RETURN_CODE 77) instead of passed."""

_outcomes = {"skipped": 0, "other": 0}


def pytest_runtest_logreport(report):
    if report.skipped:
        _outcomes["skipped"] += 1
    elif report.when == "call":
        _outcomes["other"] += 1


def pytest_sessionfinish(session, exitstatus):
    if exitstatus == 0 and _outcomes["skipped"] and not _outcomes["other"]:
        session.exitstatus = 77
