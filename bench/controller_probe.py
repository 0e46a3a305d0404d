"""A local controller wrapped so that a benchmark can watch its calls, and a block in which
the navigator builds every controller wrapped."""

from __future__ import annotations

from contextlib import contextmanager

import memnav.navigator as navigator


class ControllerProbe:
    """Passes every call on to ``inner``; a benchmark overrides ``step`` or ``observe`` to
    record what it needs."""

    def __init__(self, inner):
        self.inner = inner
        self.name, self.uses_fields = inner.name, inner.uses_fields

    def reset(self):
        self.inner.reset()

    def follow(self, route):
        self.inner.follow(route)

    def observe(self, view):
        self.inner.observe(view)

    def step(self, pose, velocity, target, stamp):
        return self.inner.step(pose, velocity, target, stamp)


@contextmanager
def probed(wrap):
    """Within the block, each controller the navigator makes is ``wrap(controller)``."""
    make = navigator.make_controller
    navigator.make_controller = lambda cfg: wrap(make(cfg))
    try:
        yield
    finally:
        navigator.make_controller = make
