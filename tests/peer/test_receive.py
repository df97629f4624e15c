"""ur_rtde 1.6.5 RTDEReceiveInterface against lava-sim.

Pytest runs the test functions. Each one runs this file again as a child process
(`python test_receive.py SCENARIO HOST`), and in the child the scenario talks to the
simulator through ur_rtde and prints one JSON result line.
"""

from __future__ import annotations

import math
import time

from peer_util import bounded, fmt, run_child

CHILD_TIMEOUT_S = 20.0


# --------------------------------------------------------------------------- child side


def _poll_distinct(readers, seconds: float):
    """Poll getTimestamp() of every reader for `seconds`. Returns, per reader, the distinct timestamps in order."""
    stamps = [[] for _ in readers]
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        for i, r in enumerate(readers):
            ts = r.getTimestamp()
            if not stamps[i] or ts != stamps[i][-1]:
                stamps[i].append(ts)
        time.sleep(0.0002)
    return stamps


def _stamp_summary(stamps):
    return {
        "distinct": len(set(stamps)),
        "first": stamps[0] if stamps else None,
        "last": stamps[-1] if stamps else None,
        "increasing": all(b > a for a, b in zip(stamps, stamps[1:])),
        "max_step": max((b - a for a, b in zip(stamps, stamps[1:])), default=None),
        "min_step": min((b - a for a, b in zip(stamps, stamps[1:])), default=None),
    }


# A poller on a loaded machine misses updates, so the rate checks below do not ask for all
# 500 of a second's updates: more than 300 distinct stamps cannot come from a stream slower
# than 300 Hz, and a smallest step of one 2 ms period shows consecutive 500 Hz packages.
MIN_DISTINCT_500HZ_PER_S = 300


def _span(summary) -> float:
    """Controller time (s) between a stream's first and last stamp."""
    return (summary["last"] or 0.0) - (summary["first"] or 0.0)


def _no_gap(summary) -> bool:
    return summary["max_step"] is not None and summary["max_step"] < 0.1


def _is_500hz(summary, seconds: float) -> bool:
    """A 500 Hz stream over a poll of `seconds` of wall time. The rate is taken over the span of
    controller time the stream covered, which must be at least half the poll: lava-sim does not
    make up late periods, so on a host that steals CPU its clock falls behind the wall."""
    step = summary["min_step"]
    span = _span(summary)
    return (
        span >= 0.5 * seconds
        and summary["distinct"] >= MIN_DISTINCT_500HZ_PER_S * span
        and summary["increasing"]
        and step is not None
        and abs(step - 0.002) < 0.0005
        and _no_gap(summary)
    )


def scenario_receive(host: str) -> dict:
    import rtde_receive

    t0 = time.monotonic()
    r = bounded("RTDEReceiveInterface(host, 500.0)", 10.0, rtde_receive.RTDEReceiveInterface, host, 500.0)
    connect_s = time.monotonic() - t0
    q_first = list(r.getActualQ())
    q_samples = []
    stamps = []
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        ts = r.getTimestamp()
        if not stamps or ts != stamps[-1]:
            stamps.append(ts)
            if len(stamps) % 25 == 0:
                q_samples.append(list(r.getActualQ()))
        time.sleep(0.0002)
    result = {
        "connect_s": connect_s,
        "stamps": _stamp_summary(stamps),
        "q_first": q_first,
        "q_last": list(r.getActualQ()),
        "q_samples": q_samples,
        "robot_mode": r.getRobotMode(),
        "safety_mode": r.getSafetyMode(),
        "runtime_state": r.getRuntimeState(),
        "connected": r.isConnected(),
    }
    bounded("r.disconnect()", 5.0, r.disconnect)
    result["connected_after_disconnect"] = r.isConnected()
    return result


def scenario_multi(host: str) -> dict:
    """Three receivers at once; the 2nd and 3rd connect while the 1st is streaming."""
    import rtde_receive

    r1 = bounded("RTDEReceiveInterface(host, 500.0)", 10.0, rtde_receive.RTDEReceiveInterface, host, 500.0)
    before = _poll_distinct([r1], 0.3)[0]
    ts1_before, wall_before = r1.getTimestamp(), time.monotonic()
    r2 = bounded("RTDEReceiveInterface(host, 500.0)", 10.0, rtde_receive.RTDEReceiveInterface, host, 500.0)
    r3 = bounded("RTDEReceiveInterface(host, 125.0)", 10.0, rtde_receive.RTDEReceiveInterface, host, 125.0)
    ts1_after, wall_after = r1.getTimestamp(), time.monotonic()
    together = _poll_distinct([r1, r2, r3], 1.0)
    # The same controller clock for every client.
    clock_skew = max(abs(r1.getTimestamp() - r.getTimestamp()) for r in (r2, r3))
    q_diff = max(abs(a - b) for a, b in zip(r1.getActualQ(), r2.getActualQ()))
    bounded("r2.disconnect()", 5.0, r2.disconnect)
    after_leave = _poll_distinct([r1, r3], 0.5)
    result = {
        "r1_before": _stamp_summary(before),
        "r1_advance_during_connects": ts1_after - ts1_before,
        "wall_during_connects": wall_after - wall_before,
        "together": [_stamp_summary(s) for s in together],
        "clock_skew": clock_skew,
        "q_diff_r1_r2": q_diff,
        "after_r2_left": [_stamp_summary(s) for s in after_leave],
        "connected": [r1.isConnected(), r3.isConnected()],
    }
    bounded("r3.disconnect()", 5.0, r3.disconnect)
    bounded("r1.disconnect()", 5.0, r1.disconnect)
    return result


SCENARIOS = {"receive": scenario_receive, "multi": scenario_multi}

if __name__ == "__main__":
    run_child(SCENARIOS)


# --------------------------------------------------------------------------- pytest side

import pytest  # noqa: E402


_fmt = fmt


def test_receive_streams_at_500hz_from_home(sim, peer):
    res = peer(sim, __file__, "receive", CHILD_TIMEOUT_S)
    info = _fmt(res)
    st = res["stamps"]
    assert _is_500hz(st, 1.0), f"not a 500 Hz stream: {st['distinct']} distinct timestamps in 1 s\n{info}"
    assert st["increasing"], f"timestamps went backwards\n{info}"
    span = st["last"] - st["first"]
    # The simulator does not make up late periods (tests/sim/src/ticker.rs), so on a machine
    # whose host steals CPU time (seen: 50 % steal, 0.832 s in 1 s) its clock falls behind.
    assert 0.7 <= span <= 1.15, f"controller timestamp advanced {span:.3f} s in 1 s of wall time\n{info}"
    assert st["max_step"] < 0.1, f"a gap of {st['max_step']:.3f} s in the data stream\n{info}"

    for q in [res["q_first"], res["q_last"], *res["q_samples"]]:
        assert len(q) == 6, f"actual_q has {len(q)} values\n{info}"
        assert all(math.isfinite(v) for v in q), f"non-finite actual_q {q}\n{info}"
        assert any(abs(v) > 1e-6 for v in q), f"actual_q is all zero\n{info}"
        err = max(abs(a - b) for a, b in zip(q, sim.home_q))
        assert err < 1e-3, f"actual_q {q} is not the configured home {sim.home_q} (max diff {err:.2e})\n{info}"

    assert res["robot_mode"] == 7, f"robot_mode {res['robot_mode']}, want 7 RUNNING\n{info}"
    assert res["safety_mode"] == 1, f"safety_mode {res['safety_mode']}, want 1 NORMAL\n{info}"
    assert res["runtime_state"] == 1, f"runtime_state {res['runtime_state']}, want 1 STOPPED (no program)\n{info}"
    assert res["connected"], f"receive interface not connected after 1 s\n{info}"
    assert not res["connected_after_disconnect"], f"still connected after disconnect()\n{info}"


def test_several_receivers_at_once(sim, peer):
    res = peer(sim, __file__, "multi", CHILD_TIMEOUT_S)
    info = _fmt(res)
    assert _is_500hz(res["r1_before"], 0.3), f"first receiver alone is not streaming\n{info}"
    lag = res["wall_during_connects"] - res["r1_advance_during_connects"]
    assert abs(lag) < 0.1, (
        f"first receiver's data fell {lag:.3f} s behind while two more clients connected\n{info}"
    )
    r1, r2, r3 = res["together"]
    # Rates over the span of controller time the stream covered (see `_is_500hz`; seen: three
    # polling clients on 2 starved cores, 0.69 s of controller time in 1 s, stamps 2 ms apart).
    assert _is_500hz(r1, 1.0), f"receiver 1 (500 Hz) stalled with 3 clients\n{info}"
    assert _is_500hz(r2, 1.0), f"receiver 2 (500 Hz) stalled with 3 clients\n{info}"
    assert _span(r3) >= 0.5 and _no_gap(r3), f"receiver 3 (125 Hz) stalled with 3 clients\n{info}"
    r3_hz = r3["distinct"] / _span(r3)
    assert r3["increasing"] and 90 <= r3_hz <= 150 and abs(r3["min_step"] - 0.008) < 0.001, (
        f"receiver 3 asked for 125 Hz and got {r3_hz:.0f} updates per s\n{info}"
    )
    # Read one after the other by a poller that may be descheduled between the reads (seen:
    # 22 ms under CPU steal); separate clocks per client would differ by their connect times.
    assert res["clock_skew"] < 0.05, f"clients see different controller clocks ({res['clock_skew']:.3f} s)\n{info}"
    assert res["q_diff_r1_r2"] < 1e-6, f"clients see different actual_q\n{info}"
    a1, a3 = res["after_r2_left"]
    assert _span(a3) >= 0.25 and _no_gap(a3), f"a client leaving stalled the others\n{info}"
    assert _is_500hz(a1, 0.5) and a3["distinct"] >= 90 * _span(a3), (
        f"a client leaving disturbed the others\n{info}"
    )
    assert all(res["connected"]), f"a receiver dropped its connection\n{info}"
