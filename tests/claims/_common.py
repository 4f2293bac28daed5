"""Shared pieces of the claims suite: example budgets per profile, the committed counterexamples
of ``proofs/instances`` and the generator mix the per-walk claims run over."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from hypothesis import settings
from hypothesis import strategies as st
from profiles import n_examples

from exactstreet.testing import (
    StreetInstance,
    corridors,
    degenerate_streets,
    instance_from_json,
    rooms_with_pockets,
    spirals,
    zigzag_funnels,
)

from .funnels import t_funnels

PROOFS = Path(__file__).resolve().parents[2] / "proofs"
INSTANCES = PROOFS / "instances"
DEEP = os.environ.get("HYPOTHESIS_PROFILE", "ci") == "deep"


def budget(n: int, /) -> settings:
    """``n`` examples in the ``ci`` profile, 25 times as many in ``deep``."""
    return settings(max_examples=n_examples(n))


def load_instance(name: str, /) -> tuple[StreetInstance, dict[str, Any]]:
    """A committed counterexample: ``proofs/instances/<name>.json`` and its verdict JSON."""
    inst = instance_from_json(json.loads((INSTANCES / f"{name}.json").read_text()), name)
    verdict = json.loads((INSTANCES / f"{name}.verdict.json").read_text())
    return inst, verdict


def walk_streets() -> st.SearchStrategy[StreetInstance]:
    """Streets for the per-walk claims: T-funnels (real detours, small scale included),
    zig-zag funnels, corridors, rooms, spirals and degenerate streets, kept small so a walk
    takes well under a second."""
    return st.one_of(t_funnels(), zigzag_funnels(1, 3), corridors(0, 3),
                     rooms_with_pockets(1, max_floor=1), spirals(2, 4),
                     degenerate_streets(max_pockets=1))
