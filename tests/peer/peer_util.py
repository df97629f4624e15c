"""Helpers shared by the peer-test children (they run as scripts, so this module sits beside them)."""

from __future__ import annotations

import os
import threading


def bounded(what: str, timeout: float, fn, *args):
    """Call a ur_rtde function that can block for minutes inside the C++ library (it waits
    up to 300 s on some registers, and forever for the first data package). The bindings
    release the GIL, so a thread with a join timeout can guard it. On a timeout, exit the
    child with a message saying which call hung."""
    box = {}

    def call():
        try:
            box["value"] = fn(*args)
        except BaseException as e:  # re-raised in the caller's thread
            box["error"] = e

    t = threading.Thread(target=call, daemon=True)
    t.start()
    t.join(timeout)
    if t.is_alive():
        print(f"TIMEOUT: {what} did not return within {timeout} s", flush=True)
        os._exit(3)
    if "error" in box:
        raise box["error"]
    return box.get("value")


RESULT_PREFIX = "PEER_RESULT "  # conftest's runner looks for this prefix


def run_child(scenarios: dict) -> None:
    """The child side of a peer test file: `python FILE SCENARIO HOST` runs one scenario
    against the simulator at HOST and prints its result as one JSON line."""
    import json
    import sys

    name, host = sys.argv[1], sys.argv[2]
    res = scenarios[name](host)
    print(RESULT_PREFIX + json.dumps(res), flush=True)
    sys.exit(0)


def fmt(res: dict) -> str:
    """A child's result and ur_rtde's own output, for an assertion message."""
    import json

    shown = {k: v for k, v in res.items() if k != "_client_output"}
    return json.dumps(shown, indent=1)[:3000] + "\n--- ur_rtde output ---\n" + res.get("_client_output", "")
