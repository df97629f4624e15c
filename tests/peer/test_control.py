"""ur_rtde 1.6.5 RTDEControlInterface against lava-sim.

Pytest runs the test functions. Each one runs this file again as a child process
(`python test_control.py SCENARIO HOST`), and in the child the scenario drives the
simulator through ur_rtde and prints one JSON result line.
"""

from __future__ import annotations

import math
import time

from peer_util import bounded, fmt, run_child


PERIOD = 0.002  # 500 Hz
STEPS = 1000  # 2 s
AMPLITUDE = 0.2  # rad, on joints 0 and 5
SPEED, ACC, LOOKAHEAD, GAIN = 0.5, 0.5, 0.1, 300.0


def bump(t: float) -> float:
    """A sine-shaped bump of 0..1..0 over the 2 s stream: zero velocity at both ends, so
    servoStop at the end does not have to stop a moving arm (peak speed 0.31 rad/s)."""
    return 0.5 * (1.0 - math.cos(2.0 * math.pi * t / (STEPS * PERIOD)))


def target_at(q0, i: int):
    s = AMPLITUDE * bump((i + 1) * PERIOD)
    q = list(q0)
    q[0] += s
    q[5] -= s
    return q


# --------------------------------------------------------------------------- child side


def _wait_runtime_state(r, want: int, timeout: float):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if r.getRuntimeState() == want:
            return time.monotonic() - t0
        time.sleep(0.002)
    return None


def scenario_servo(host: str) -> dict:
    import rtde_control
    import rtde_receive

    t0 = time.monotonic()
    c = bounded("RTDEControlInterface(host)", 15.0, rtde_control.RTDEControlInterface, host)
    connect_s = time.monotonic() - t0
    r = bounded("RTDEReceiveInterface(host, 500.0)", 10.0, rtde_receive.RTDEReceiveInterface, host, 500.0)
    program_running = c.isProgramRunning()
    runtime_before = r.getRuntimeState()
    q0 = list(r.getActualQ())

    oks = []
    targets, actual, stamps, runtime = [], [], [], []
    t_start = time.monotonic()
    for i in range(STEPS):
        t_cycle = c.initPeriod()
        q = target_at(q0, i)
        oks.append(bool(c.servoJ(q, SPEED, ACC, PERIOD, LOOKAHEAD, GAIN)))
        targets.append(q)
        actual.append(list(r.getActualQ()))
        stamps.append(r.getTimestamp())
        runtime.append(r.getRuntimeState())
        # A refused servoJ can take ~4 s each inside ur_rtde: stop at the first one, and
        # stop a stream that runs far slower than real time.
        if not oks[-1] or time.monotonic() - t_start > 6.0:
            break
        c.waitPeriod(t_cycle)
    stream_s = time.monotonic() - t_start
    # The reading taken in cycle i comes from a state packet that is up to a cycle old;
    # also record what the arm does just after the stream.
    tail = []
    for _ in range(50):
        tail.append(list(r.getActualQ()))
        time.sleep(PERIOD)

    servo_stop_ok = bool(bounded("servoStop()", 5.0, c.servoStop))
    time.sleep(0.3)
    q_settled = list(r.getActualQ())
    t_stop = time.monotonic()
    bounded("stopScript()", 5.0, c.stopScript)
    stop_script_s = time.monotonic() - t_stop
    stopped_after = _wait_runtime_state(r, 1, 1.0)
    runtime_after = r.getRuntimeState()
    t_disc = time.monotonic()
    bounded("c.disconnect()", 5.0, c.disconnect)
    disconnect_s = time.monotonic() - t_disc
    ctrl_connected_after = c.isConnected()
    recv_still_connected = r.isConnected()
    bounded("r.disconnect()", 5.0, r.disconnect)

    n = len(targets)
    half = n // 2
    err_second_half = max(
        (abs(a - b) for tq, aq in zip(targets[half:], actual[half:]) for a, b in zip(aq, tq)), default=None
    )
    # Best error over a shift of k cycles (a lag the sim may model), for the report only.
    lag_errors = {}
    for k in (0, 5, 10, 25, 50):
        lag_errors[k] = max(
            (abs(a - b) for tq, aq in zip(targets[half - k:n - k], actual[half:]) for a, b in zip(aq, tq)),
            default=None,
        )
    moved_j0 = max(abs(aq[0] - q0[0]) for aq in actual + tail)
    moved_j5 = max(abs(aq[5] - q0[5]) for aq in actual + tail)
    return {
        "connect_s": connect_s,
        "program_running": program_running,
        "runtime_before": runtime_before,
        "q0": q0,
        "n_true": sum(oks),
        "n_calls": len(oks),
        "first_false": oks.index(False) if False in oks else None,
        "stream_s": stream_s,
        "runtime_during": sorted(set(runtime)),
        "stamps_distinct": len(set(stamps)),
        "err_second_half": err_second_half,
        "err_by_lag_cycles": lag_errors,
        "moved_j0": moved_j0,
        "moved_j5": moved_j5,
        "peak_target_j0": max((t[0] for t in targets), default=q0[0]) - q0[0],
        "servo_stop_ok": servo_stop_ok,
        "q_settled": q_settled,
        "final_target": targets[-1] if targets else q0,
        "stop_script_s": stop_script_s,
        "stopped_after_s": stopped_after,
        "runtime_after": runtime_after,
        "disconnect_s": disconnect_s,
        "ctrl_connected_after": ctrl_connected_after,
        "recv_still_connected": recv_still_connected,
    }


def scenario_reconnect(host: str) -> dict:
    """Connect, stop, disconnect; then a second control session on the same controller."""
    import rtde_control
    import rtde_receive

    r = bounded("RTDEReceiveInterface(host, 500.0)", 10.0, rtde_receive.RTDEReceiveInterface, host, 500.0)
    out = {"sessions": []}
    for _ in range(2):
        c = bounded("RTDEControlInterface(host)", 15.0, rtde_control.RTDEControlInterface, host)
        running = c.isProgramRunning()
        q = list(r.getActualQ())
        oks = []
        for _ in range(100):
            t_cycle = c.initPeriod()
            oks.append(bool(c.servoJ(q, SPEED, ACC, PERIOD, LOOKAHEAD, GAIN)))
            if not oks[-1]:
                break
            c.waitPeriod(t_cycle)
        stop_ok = bool(bounded("servoStop()", 5.0, c.servoStop))
        bounded("stopScript()", 5.0, c.stopScript)
        stopped_after = _wait_runtime_state(r, 1, 1.0)
        bounded("c.disconnect()", 5.0, c.disconnect)
        out["sessions"].append(
            {"running": running, "n_true": sum(oks), "servo_stop_ok": stop_ok, "stopped_after_s": stopped_after}
        )
    out["recv_connected"] = r.isConnected()
    bounded("r.disconnect()", 5.0, r.disconnect)
    return out


def scenario_watchdog(host: str) -> dict:
    """setWatchdog(10 Hz), kick it for 0.5 s, then stop kicking: the program must stop."""
    import rtde_control
    import rtde_receive

    c = bounded("RTDEControlInterface(host)", 15.0, rtde_control.RTDEControlInterface, host)
    r = bounded("RTDEReceiveInterface(host, 500.0)", 10.0, rtde_receive.RTDEReceiveInterface, host, 500.0)
    set_ok = bool(bounded("setWatchdog(10.0)", 5.0, c.setWatchdog, 10.0))
    kicks = []
    end = time.monotonic() + 0.5
    while time.monotonic() < end:
        kicks.append(bool(c.kickWatchdog()))
        if not kicks[-1]:
            break
        time.sleep(0.01)
    runtime_while_kicked = r.getRuntimeState()
    t_quiet = time.monotonic()
    stopped_after = _wait_runtime_state(r, 1, 2.0)
    quiet_s = time.monotonic() - t_quiet
    # The state package that reports runtime_state 1 must also clear "program running"
    # (robot_status_bits bit 1), which is what isProgramRunning() reads.
    status_bits_after = r.getRobotStatus()
    # The control interface reads its own state package, on its own connection and thread:
    # it sees the stop a period or two after the receive interface (more on a loaded host).
    # Wait for its view, within a bound, before asking it.
    t_seen = time.monotonic()
    while c.isProgramRunning() and time.monotonic() - t_seen < 1.0:
        time.sleep(0.002)
    control_view_lag_s = time.monotonic() - t_seen
    running_after = c.isProgramRunning()
    bounded("c.disconnect()", 5.0, c.disconnect)
    bounded("r.disconnect()", 5.0, r.disconnect)
    return {
        "set_ok": set_ok,
        "kicks_true": sum(kicks),
        "kicks": len(kicks),
        "runtime_while_kicked": runtime_while_kicked,
        "stopped_after_s": stopped_after,
        "quiet_s": quiet_s,
        "status_bits_after": status_bits_after,
        "control_view_lag_s": control_view_lag_s,
        "running_after": running_after,
    }


SCENARIOS = {"servo": scenario_servo, "reconnect": scenario_reconnect, "watchdog": scenario_watchdog}

if __name__ == "__main__":
    run_child(SCENARIOS)


# --------------------------------------------------------------------------- pytest side

import pytest  # noqa: E402


_fmt = fmt


def test_servoj_stream_moves_the_arm(fresh_sim, peer):
    res = peer(fresh_sim, __file__, "servo", 40.0)
    info = _fmt(res)
    assert res["program_running"], f"control script not running after connect\n{info}"
    assert res["runtime_before"] == 2, f"runtime_state {res['runtime_before']} after connect, want 2\n{info}"
    err0 = max(abs(a - b) for a, b in zip(res["q0"], fresh_sim.home_q))
    assert err0 < 1e-3, f"arm did not start at the configured home {fresh_sim.home_q}\n{info}"

    assert res["n_true"] == res["n_calls"] == STEPS, (
        f"{res['n_calls'] - res['n_true']} of {res['n_calls']} servoJ calls returned False "
        f"(first at call {res['first_false']})\n{info}"
    )
    # 2 s nominal; a host that steals CPU (seen: 50 % steal) stretches the client's own loop to
    # 3.7 s, so the bound is 5 s: a servoJ waiting on each reply blocks far longer.
    assert res["stream_s"] < 5.0, f"1000 servoJ at 500 Hz took {res['stream_s']:.2f} s (servoJ blocked?)\n{info}"
    assert res["runtime_during"] == [2], f"runtime_state while servoing: {res['runtime_during']}\n{info}"
    assert res["stamps_distinct"] >= 600, f"receive side saw only {res['stamps_distinct']} states in 2 s (want > 300 per s)\n{info}"

    assert res["moved_j0"] > 0.1, f"joint 0 moved only {res['moved_j0']:.4f} rad (target bump 0.2 rad)\n{info}"
    assert res["moved_j5"] > 0.1, f"joint 5 moved only {res['moved_j5']:.4f} rad (target bump 0.2 rad)\n{info}"
    assert res["moved_j0"] < AMPLITUDE + 0.05, f"joint 0 overshot: {res['moved_j0']:.4f} rad\n{info}"
    assert res["err_second_half"] < 0.05, (
        f"max tracking error over the second half {res['err_second_half']:.4f} rad >= 0.05\n{info}"
    )

    assert res["servo_stop_ok"], f"servoStop() returned False\n{info}"
    settle = max(abs(a - b) for a, b in zip(res["q_settled"], res["final_target"]))
    assert settle < 0.05, f"after servoStop the arm is {settle:.4f} rad from the last target\n{info}"

    assert res["stopped_after_s"] is not None and res["runtime_after"] == 1, (
        f"runtime_state did not return to 1 within 1 s of stopScript (now {res['runtime_after']})\n{info}"
    )
    assert res["stop_script_s"] < 2.0, f"stopScript() took {res['stop_script_s']:.2f} s\n{info}"
    assert res["disconnect_s"] < 3.0, f"disconnect() took {res['disconnect_s']:.2f} s\n{info}"
    assert not res["ctrl_connected_after"], f"control interface still connected after disconnect()\n{info}"
    assert res["recv_still_connected"], f"the receive client lost its connection when control left\n{info}"


def test_control_reconnects_after_disconnect(fresh_sim, peer):
    res = peer(fresh_sim, __file__, "reconnect", 40.0)
    info = _fmt(res)
    for k, s in enumerate(res["sessions"], 1):
        assert s["running"], f"session {k}: control script not running after connect\n{info}"
        assert s["n_true"] == 100, f"session {k}: only {s['n_true']}/100 servoJ returned True\n{info}"
        assert s["servo_stop_ok"], f"session {k}: servoStop() returned False\n{info}"
        assert s["stopped_after_s"] is not None, f"session {k}: runtime_state not 1 after stopScript\n{info}"
    assert res["recv_connected"], f"receive client dropped while control sessions came and went\n{info}"


def test_watchdog_stops_program_when_not_kicked(fresh_sim, peer):
    res = peer(fresh_sim, __file__, "watchdog", 30.0)
    info = _fmt(res)
    assert res["set_ok"], f"setWatchdog(10 Hz) returned False\n{info}"
    assert res["kicks_true"] == res["kicks"] > 0, f"kickWatchdog() returned False\n{info}"
    assert res["runtime_while_kicked"] == 2, f"program stopped although the watchdog was kicked\n{info}"
    assert res["stopped_after_s"] is not None and res["stopped_after_s"] < 1.0, (
        f"program still running {res['quiet_s']:.2f} s after the last kick of a 10 Hz watchdog\n{info}"
    )
    assert res["status_bits_after"] & 0b10 == 0, (
        f"robot_status_bits {res['status_bits_after']:#b} still say 'program running' with runtime_state 1\n{info}"
    )
    assert not res["running_after"], (
        f"isProgramRunning() still True {res['control_view_lag_s']:.2f} s after the receive interface saw "
        f"the watchdog stop\n{info}"
    )
