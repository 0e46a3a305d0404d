"""Fuzzes the navigator's Python boundary with atheris: random point clouds, poses (jumps
among them, and poses flagged bad), tracks and stamps through ``update_scan``,
``update_tracks`` and ``control``.

    .venv/bin/python tests/fuzz/fuzz_navigator.py -max_total_time=300 [corpus folder]

(``scripts/fuzz.sh`` runs it.) Each input is a short sequence of calls on one navigator. A
call may refuse its input with a ValueError (``ConfigError`` is one), or a RuntimeError of
the navigator's own for a call out of order (``control`` before any scan); anything else that
escapes, a crash, a hang (libFuzzer's ``-timeout``), or a command that is not finite or
leaves the robot's limits from the velocity it was given is a failure that atheris reports
with the input that made it.
"""

from __future__ import annotations

import math
import sys

import atheris
import numpy as np

with atheris.instrument_imports():
    import memnav
    from memnav import _core
    from memnav.config import MemnavConfig

CONFIG = MemnavConfig().replace("perception.mode", "external")
LIMITS = CONFIG.robot
DT = CONFIG.control.dt
NAV = memnav.Navigator(CONFIG)
# Values a sensor or a caller can send: ordinary ones most of the time, then the edges.
SPECIAL = (math.nan, math.inf, -math.inf, 0.0, -0.0, 1e-300, 1e300, -1e6, 1e6)


def number(fdp: atheris.FuzzedDataProvider, scale: float) -> float:
    """A float: usually uniform in [-scale, scale], sometimes a special value."""
    if fdp.ConsumeIntInRange(0, 15) == 0:
        return SPECIAL[fdp.ConsumeIntInRange(0, len(SPECIAL) - 1)]
    return fdp.ConsumeFloatInRange(-scale, scale)


def points(fdp: atheris.FuzzedDataProvider) -> np.ndarray:
    n = fdp.ConsumeIntInRange(0, 3000)
    cloud = np.random.default_rng(fdp.ConsumeIntInRange(0, 2**31)).uniform(-12.0, 12.0, (n, 3))
    for _ in range(fdp.ConsumeIntInRange(0, 4)):  # a few bad points
        if n:
            cloud[fdp.ConsumeIntInRange(0, n - 1), fdp.ConsumeIntInRange(0, 2)] = number(fdp, 100.0)
    return cloud


def pose(fdp: atheris.FuzzedDataProvider) -> tuple:
    return (number(fdp, 20.0), number(fdp, 20.0), number(fdp, 4.0))


def tracks(fdp: atheris.FuzzedDataProvider) -> list:
    return [_core.Track(fdp.ConsumeIntInRange(0, 5), np.array([number(fdp, 10.0), number(fdp, 10.0)]),
                        np.array([number(fdp, 2.0), number(fdp, 2.0)]), abs(number(fdp, 1.0)))
            for _ in range(fdp.ConsumeIntInRange(0, 6))]


def check_command(cmd, velocity) -> None:
    v, omega = cmd.v, cmd.omega
    if not (math.isfinite(v) and math.isfinite(omega)):
        raise AssertionError(f"command not finite: {v}, {omega}")
    if not (LIMITS.v_min - 1e-9 <= v <= LIMITS.v_max + 1e-9 and abs(omega) <= LIMITS.omega_max + 1e-9):
        raise AssertionError(f"command outside the limits: {v}, {omega}")
    v0, w0 = velocity
    if all(math.isfinite(x) for x in velocity) and LIMITS.v_min <= v0 <= LIMITS.v_max \
            and abs(w0) <= LIMITS.omega_max:
        if abs(v - v0) > LIMITS.accel_max * DT + 1e-9 or abs(omega - w0) > LIMITS.alpha_max * DT + 1e-9:
            raise AssertionError(f"command {v}, {omega} beyond the acceleration limits from {v0}, {w0}")


def one_call(fdp: atheris.FuzzedDataProvider, stamp: float) -> None:
    kind = fdp.ConsumeIntInRange(0, 3)
    try:
        if kind == 0:
            x, y, yaw = pose(fdp)
            NAV.update_scan(points(fdp), memnav.pose_matrix(x, y, 0.5, yaw), stamp,
                            pose_ok=fdp.ConsumeIntInRange(0, 7) != 0)
        elif kind == 1:
            NAV.update_tracks(tracks(fdp), stamp)
        elif kind == 2:
            velocity = (number(fdp, 1.2), number(fdp, 2.5))
            goal = (number(fdp, 30.0), number(fdp, 30.0))
            check_command(NAV.control(pose(fdp), velocity, goal, stamp), velocity)
        else:
            NAV.reset()
    except ValueError:
        pass  # a refused input, with a message; the navigator stays usable
    except RuntimeError as error:
        if not str(error).startswith("Navigator."):
            raise  # only the navigator's own usage errors (control before any scan) are expected


def TestOneInput(data: bytes) -> None:
    fdp = atheris.FuzzedDataProvider(data)
    stamp = fdp.ConsumeFloatInRange(0.0, 1e4)
    for _ in range(fdp.ConsumeIntInRange(1, 8)):
        # Stamps mostly move on by a control period, sometimes jump or go back.
        stamp += DT if fdp.ConsumeIntInRange(0, 7) else number(fdp, 5.0)
        one_call(fdp, stamp)


if __name__ == "__main__":
    atheris.Setup(sys.argv, TestOneInput)
    atheris.Fuzz()
