"""Example budgets by hypothesis profile: the one place a test's ``max_examples`` comes from.

A test states the count of the full run (``EXACTSTREET_SLOW=1``); the default run (the ``ci``
or ``dev`` profile without the switch) draws half of it, and :func:`n_examples` scales it by the
profile chosen with ``HYPOTHESIS_PROFILE``, so ``deep`` is deeper everywhere, not only for tests
that leave ``max_examples`` to the profile (``ci`` 50 by default and 100 in the full run,
``deep`` 2500).  A test whose default run needs a smaller share states both counts,
``n_examples(n, full=m)``.  The profiles themselves are registered in ``tests/conftest.py``;
their meaning is documented there and in ``docs/testing.md``.

>>> n_examples(40) == (40 if SLOW or PROFILE not in ("ci", "dev") else 20) * SCALE[PROFILE]
True
"""

from __future__ import annotations

import os

from hypothesis import settings

#: The profile of this run (``tests/conftest.py`` loads the same one).
PROFILE = os.environ.get("HYPOTHESIS_PROFILE", "ci")
#: Examples per example of the default run: ``ci``, ``dev`` and ``large`` run the stated counts,
#: ``deep`` 25 times as many.
SCALE = {"ci": 1, "dev": 1, "deep": 25, "large": 1}
#: ``max_examples`` of a test that states no count (``ci``; ``deep`` scales it like the rest).
BASE = 100
#: The slow switch (``docs/testing.md``): with ``EXACTSTREET_SLOW=1`` the tests marked ``slow``
#: run (``tests/conftest.py`` skips them otherwise) and every test sized by :func:`full_or`, or
#: by ``n_examples(n, full=m)``, takes its full size.  One switch for both, so "the full run"
#: means one thing.
SLOW = os.environ.get("EXACTSTREET_SLOW") == "1"


def full_or(default, full):
    """``full`` in the full run (``EXACTSTREET_SLOW=1``), ``default`` otherwise: the size of a
    deterministic check (pairs of a street, teeth of a comb) that the default run samples
    because the whole of it costs more than its share of the five-minute budget."""
    return full if SLOW else default


def n_examples(n: int, /, env: str | None = None, *, full: int | None = None) -> int:
    """Examples for a test, scaled by the profile.  Alone, ``n`` is the full run's count
    (``EXACTSTREET_SLOW=1``) and the default run draws half of it, rounded up; with ``full``,
    ``n`` is the default run's count and ``full`` the full run's (for the tests whose default
    is a smaller share).  ``deep`` scales the full count by 25.  ``env`` names a variable that,
    when set, gives the count directly (a knob for one family, e.g. ``WORLD_EXAMPLES=400``)."""
    if env is not None and os.environ.get(env):
        return int(os.environ[env])
    whole = n if full is None else full
    default = -(-n // 2) if full is None else n  # half of the full count, unless stated
    n = default if not SLOW and PROFILE in ("ci", "dev") else whole
    return n * SCALE.get(PROFILE, 1)


def budget(n: int, /, env: str | None = None, *, full: int | None = None) -> settings:
    """A ``settings`` decorator with :func:`n_examples` ``(n, env, full=full)`` examples (the
    profile gives everything else)."""
    return settings(max_examples=n_examples(n, env, full=full))
