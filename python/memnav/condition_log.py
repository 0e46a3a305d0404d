"""A log of conditions that would otherwise go unsaid: it says when one begins and when it
ends, not at every step it lasts."""

from __future__ import annotations

import logging

__all__ = ["ConditionLog"]


class ConditionLog:
    """Conditions by name, each on or off; ``update`` logs a warning when one turns on and
    an info line when it turns off again."""

    def __init__(self, logger: logging.Logger):
        self._log = logger
        self._on: set[str] = set()

    def update(self, name: str, on: bool, began: str, ended: str) -> None:
        """Condition ``name`` is ``on`` now; ``began`` and ``ended`` are the messages for its
        turning on and off."""
        if on and name not in self._on:
            self._on.add(name)
            self._log.warning(began)
        elif not on and name in self._on:
            self._on.discard(name)
            self._log.info(ended)

    def reset(self) -> None:
        """Every condition off, unsaid: a new episode."""
        self._on.clear()
