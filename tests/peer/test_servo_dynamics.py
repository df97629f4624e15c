"""ur_rtde 1.6.5 servoJ streams that a real UR5e follows, against lava-sim's servo model.

The patterns are the ones users write from ur_rtde's own README: the servoj example (start at
the current joints, add 0.001 rad to joints 0 and 1 every 2 ms inside initPeriod/waitPeriod,
servoJ(q, 0.5, 0.5, 0.002, 0.1, 300)), a sine started at full speed, a jump no arm can follow
(protective stop, then the dashboard unlock), and the same stream with a higher gain and a
shorter lookahead. Pytest runs the test functions; each runs this file again as a child
process (`python test_servo_dynamics.py SCENARIO HOST`) that drives the simulator through
ur_rtde and prints one JSON result line.
"""

from __future__ import annotations

import math
import time

from peer_util import bounded, fmt, run_child


DT = 1.0 / 500  # the README's dt
VELOCITY, ACCELERATION = 0.5, 0.5  # unused by servoj, as in the README
LOOKAHEAD, GAIN = 0.1, 300  # the README's values


# --------------------------------------------------------------------------- child side


def _connect(host: str):
    import rtde_control
    import rtde_receive

    c = bounded("RTDEControlInterface(host)", 15.0, rtde_control.RTDEControlInterface, host)
    r = bounded("RTDEReceiveInterface(host, 500.0)", 10.0, rtde_receive.RTDEReceiveInterface, host, 500.0)
    return c, r


def _stream(c, r, targets, lookahead: float, gain: float) -> dict:
    """servoJ each target in turn inside initPeriod/waitPeriod; record what the receiver saw."""
    oks, actual, stamps, safety = [], [], [], []
    t0 = time.monotonic()
    for q in targets:
        t_start = c.initPeriod()
        oks.append(bool(c.servoJ(list(q), VELOCITY, ACCELERATION, DT, lookahead, gain)))
        actual.append(list(r.getActualQ()))
        stamps.append(r.getTimestamp())
        safety.append(r.getSafetyMode())
        # A refused servoJ can take seconds inside ur_rtde: stop at the first one.
        if not oks[-1]:
            break
        c.waitPeriod(t_start)
    return {
        "oks": oks,
        "actual": actual,
        "stamps": stamps,
        "safety": safety,
        "stream_s": time.monotonic() - t0,
    }


def _lag_s(targets, run, joint: int, slope: float, base: float) -> float | None:
    """Median time lag over the second half of a ramp on `joint` with `slope` rad per call:
    for each reading, the call whose target equals the actual position, and how much
    controller time lies between that call and the reading."""
    stamps, actual = run["stamps"], run["actual"]
    n = len(actual)
    lags = []
    for i in range(n // 2, n):
        k = (actual[i][joint] - base) / slope  # the call whose target the arm is at now
        lo = math.floor(k)
        if lo < 0 or lo + 1 >= n:
            continue
        stamp_k = stamps[lo] + (k - lo) * (stamps[lo + 1] - stamps[lo])
        lags.append(stamps[i] - stamp_k)
    if not lags:
        return None
    lags.sort()
    return lags[len(lags) // 2]


def _summary(run) -> dict:
    return {
        "n_true": sum(run["oks"]),
        "n_calls": len(run["oks"]),
        "first_false": run["oks"].index(False) if False in run["oks"] else None,
        "safety_seen": sorted(set(run["safety"])),
        "stream_s": run["stream_s"],
        "stamps_distinct": len(set(run["stamps"])),
    }


def _finish(c, r) -> None:
    bounded("servoStop()", 5.0, c.servoStop)
    bounded("stopScript()", 5.0, c.stopScript)
    bounded("c.disconnect()", 5.0, c.disconnect)
    bounded("r.disconnect()", 5.0, r.disconnect)


def _readme_targets(q0, n: int):
    """The README's loop: servoJ(joint_q), then joint_q[0] += 0.001, joint_q[1] += 0.001."""
    out, q = [], list(q0)
    for _ in range(n):
        out.append(list(q))
        q[0] += 0.001
        q[1] += 0.001
    return out


def scenario_readme(host: str) -> dict:
    c, r = _connect(host)
    q0 = list(r.getActualQ())
    targets = _readme_targets(q0, 1000)
    run = _stream(c, r, targets, LOOKAHEAD, GAIN)
    time.sleep(0.5)  # the last target held: the arm settles on it
    q_end = list(r.getActualQ())
    safety_end = r.getSafetyMode()
    _finish(c, r)
    return {
        **_summary(run),
        "moved_j0": q_end[0] - q0[0],
        "moved_j1": q_end[1] - q0[1],
        "target_moved": targets[-1][0] - q0[0],
        "lag_j0_s": _lag_s(targets, run, 0, 0.001, q0[0]),
        "lag_j1_s": _lag_s(targets, run, 1, 0.001, q0[1]),
        "safety_end": safety_end,
    }


def scenario_sine(host: str) -> dict:
    c, r = _connect(host)
    q0 = list(r.getActualQ())
    targets = []
    for i in range(1500):
        q = list(q0)
        q[0] += 0.3 * math.sin(2.0 * math.pi * 0.5 * (i + 1) * DT)  # 0.94 rad/s at once
        targets.append(q)
    run = _stream(c, r, targets, LOOKAHEAD, GAIN)
    held = _stream(c, r, [targets[-1]] * 500, LOOKAHEAD, GAIN)  # hold the final target
    q_end = list(r.getActualQ())
    _finish(c, r)
    peak = max(abs(a[0] - q0[0]) for a in run["actual"])
    return {
        **_summary(run),
        "held": _summary(held),
        "peak_j0": peak,
        "settle_error": max(abs(a - b) for a, b in zip(q_end, targets[-1])),
    }


def scenario_jump(host: str) -> dict:
    import dashboard_client

    c, r = _connect(host)
    q0 = list(r.getActualQ())
    q = list(q0)
    q[0] += 1.5  # 750 rad/s in one period
    bounded("servoJ(jump)", 6.0, c.servoJ, q, VELOCITY, ACCELERATION, DT, LOOKAHEAD, GAIN)
    t0 = time.monotonic()
    while time.monotonic() - t0 < 2.0 and r.getSafetyMode() != 3:
        time.sleep(0.002)
    safety_after_jump = r.getSafetyMode()
    runtime_after_jump = r.getRuntimeState()
    moved = max(abs(a - b) for a, b in zip(r.getActualQ(), q0))
    d = dashboard_client.DashboardClient(host)
    bounded("dashboard connect()", 5.0, d.connect)
    bounded("unlockProtectiveStop()", 5.0, d.unlockProtectiveStop)
    t1 = time.monotonic()
    while time.monotonic() - t1 < 2.0 and r.getSafetyMode() != 1:
        time.sleep(0.002)
    safety_after_unlock = r.getSafetyMode()
    bounded("dashboard disconnect()", 5.0, d.disconnect)
    bounded("c.disconnect()", 10.0, c.disconnect)
    bounded("r.disconnect()", 5.0, r.disconnect)
    return {
        "safety_after_jump": safety_after_jump,
        "runtime_after_jump": runtime_after_jump,
        "moved_after_jump": moved,
        "safety_after_unlock": safety_after_unlock,
    }


def scenario_gains(host: str) -> dict:
    """The README stream with the README's servo law, then with gain 1000 / lookahead 0.05."""
    c, r = _connect(host)
    out = {}
    for name, lookahead, gain in (("default", LOOKAHEAD, GAIN), ("tight", 0.05, 1000)):
        q0 = list(r.getActualQ())
        targets = _readme_targets(q0, 600)
        run = _stream(c, r, targets, lookahead, gain)
        bounded("servoStop()", 5.0, c.servoStop)
        time.sleep(0.4)  # at rest again before the next stream
        out[name] = {
            **_summary(run),
            "lag_s": _lag_s(targets, run, 0, 0.001, q0[0]),
            "worst_error": max(abs(a[0] - t[0]) for a, t in zip(run["actual"][300:], targets[300:])),
        }
    _finish(c, r)
    return out


SCENARIOS = {"readme": scenario_readme, "sine": scenario_sine, "jump": scenario_jump, "gains": scenario_gains}

if __name__ == "__main__":
    run_child(SCENARIOS)


# --------------------------------------------------------------------------- pytest side

import pytest  # noqa: E402


_fmt = fmt


def _all_accepted(res: dict, n: int, info: str) -> None:
    assert res["n_true"] == res["n_calls"] == n, (
        f"{res['n_calls'] - res['n_true']} of {res['n_calls']} servoJ calls returned False "
        f"(first at call {res['first_false']})\n{info}"
    )
    assert res["safety_seen"] == [1], f"safety modes seen while streaming: {res['safety_seen']}\n{info}"


def test_readme_servoj_example_is_followed_with_a_lag(fresh_sim, peer):
    res = peer(fresh_sim, __file__, "readme", 40.0)
    info = _fmt(res)
    _all_accepted(res, 1000, info)
    assert res["safety_end"] == 1, f"safety mode {res['safety_end']} after the stream\n{info}"
    for j in ("j0", "j1"):
        moved = res[f"moved_{j}"]
        assert 0.9 <= moved <= 1.05, f"{j} moved {moved:.4f} rad, the targets ~1 rad\n{info}"
        lag = res[f"lag_{j}_s"]
        # One lookahead time (0.1 s) plus the controller's pipeline and a state period.
        assert lag is not None and 0.07 <= lag <= 0.16, f"{j} lags the targets by {lag} s\n{info}"


def test_sine_started_at_full_speed_runs_and_a_held_target_settles(fresh_sim, peer):
    res = peer(fresh_sim, __file__, "sine", 40.0)
    info = _fmt(res)
    _all_accepted(res, 1500, info)
    _all_accepted(res["held"], 500, info)
    assert 0.2 <= res["peak_j0"] <= 0.33, f"joint 0 swung {res['peak_j0']:.4f} rad (sine 0.3 rad)\n{info}"
    assert res["settle_error"] < 0.01, f"{res['settle_error']:.4f} rad from the held target\n{info}"


def test_a_jump_protective_stops_and_the_dashboard_unlocks(fresh_sim, peer):
    res = peer(fresh_sim, __file__, "jump", 40.0)
    info = _fmt(res)
    assert res["safety_after_jump"] == 3, f"safety mode {res['safety_after_jump']} after a 1.5 rad jump\n{info}"
    assert res["runtime_after_jump"] == 1, f"the program still runs after a protective stop\n{info}"
    assert res["moved_after_jump"] < 0.05, f"the arm moved {res['moved_after_jump']:.4f} rad towards the jump\n{info}"
    assert res["safety_after_unlock"] == 1, f"safety mode {res['safety_after_unlock']} after unlock\n{info}"


def test_a_higher_gain_and_shorter_lookahead_track_closer(fresh_sim, peer):
    res = peer(fresh_sim, __file__, "gains", 40.0)
    info = _fmt(res)
    d, t = res["default"], res["tight"]
    _all_accepted(d, 600, info)
    _all_accepted(t, 600, info)
    assert d["lag_s"] is not None and t["lag_s"] is not None, info
    assert t["lag_s"] < 0.75 * d["lag_s"], (
        f"gain 1000 / lookahead 0.05 lags {t['lag_s']:.4f} s, the defaults {d['lag_s']:.4f} s\n{info}"
    )
    assert t["worst_error"] < d["worst_error"], info
