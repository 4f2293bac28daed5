"""Whole walks are invariant under the symmetries of the problem (world level, exact).

Based on: docs/design.md sections 2.3 and 2.8 (labels, orders and handles carry no coordinate; the
step unit ``u`` is a parameter) and the paper's strategy, section 3.1, which names no direction
but ``g_l`` / ``g_r``.  A full walk (the :class:`~exactstreet.robot.world.World` loop of
:func:`exactstreet.robot.simulate.simulate`) must map exactly under:

* **relabelling handles** — the policy is wrapped so that it sees every handle through a
  bijection ``f`` and its commands are mapped back: the same commands, the same path;
* **translation** by a rational vector: the same commands, the path translated;
* **scaling** by a rational ``c > 0`` with the unit scaled by ``c``: the same commands (the
  stage lengths are in units), the path scaled;
* **rotation** by the exact rotation with cosine 3/5 and sine 4/5: the same commands, the path
  rotated (distances are preserved exactly);
* **mirroring** ``x -> -x``: left and right swap, so the mirrored walk with ``first="left"`` is
  the mirror image of the walk with ``first="right"`` — the same commands toward the same
  vertices, the path mirrored.

Commands are compared as ``(kind, vertex walked toward, length, resume, eps, factor)``; every
path point is compared exactly (``sign(a - b) == 0``).
"""

from __future__ import annotations

from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import n_examples

from exactstreet.geometry.polygon import Polygon
from exactstreet.numbers.algebraic import sign
from exactstreet.numbers.rational import Q
from exactstreet.policies import FunnelStrategy
from exactstreet.robot.sensor import EventView, GapView, MoveToward
from exactstreet.robot.simulate import simulate
from exactstreet.streets.examples import load
from exactstreet.streets.formats import input_vertices, parse_json
from exactstreet.streets.street import Street
from exactstreet.testing import zigzag_funnels

NAMES = ("funnel", "funnel-split", "zigzag")


def _input(name):
    inp = parse_json(load(name))
    return input_vertices(inp.polygon), inp.s, inp.t


def _street(V, s, t):
    return Street.from_input(Polygon.from_points([(Q(x), Q(y)) for x, y in V]), s, t)


def _walk(V, s, t, *, unit=1, first="right", policy=None):
    p = policy or FunnelStrategy("oracle", first=first)
    return simulate(_street(V, s, t), p, unit=unit, oracle=True, max_moves=100)


def _commands(walk):
    P = walk.street.polygon
    out = []
    for step in walk.steps:
        c, r = step.record.command, step.record
        toward = None if r.toward is None else P.input_index(r.toward)
        if isinstance(c, MoveToward):
            out.append(("toward", toward, c.length, c.resume, c.eps, c.factor))
        else:
            out.append(("target", toward))
    return out


def _same_path(walk, expected):
    assert len(walk.path) == len(expected)
    for i, (got, want) in enumerate(zip(walk.path, expected, strict=True)):
        assert sign(got[0] - want[0]) == 0 and sign(got[1] - want[1]) == 0, i


def _check(base, other, T):
    assert base.reached and other.reached, (base.outcome, other.outcome)
    assert _commands(other) == _commands(base)
    _same_path(other, [T(p) for p in base.path])


class Relabelled:
    """``policy`` seeing every handle ``h`` as ``f(h) = 7 h + 3``, its commands mapped back."""

    def __init__(self, policy):
        self.policy = policy
        self.name = policy.name

    @staticmethod
    def _obs(o):
        def f(h):
            return 7 * h + 3

        return replace(
            o, gaps=tuple(GapView(f(g.handle), g.label, g.primitive) for g in o.gaps),
            collinear=tuple(tuple(f(h) for h in grp) for grp in o.collinear),
            events=tuple(EventView(e.kind, tuple(map(f, e.before)), tuple(map(f, e.after)),
                                   e.point_index) for e in o.events),
            oracle=None if o.oracle is None else
            tuple(None if h is None else f(h) for h in o.oracle))

    @staticmethod
    def _cmd(c):
        if isinstance(c, MoveToward):
            assert (c.handle - 3) % 7 == 0
            return replace(c, handle=(c.handle - 3) // 7)
        return c

    def start(self, o):
        return self._cmd(self.policy.start(self._obs(o)))

    def step(self, o):
        return self._cmd(self.policy.step(self._obs(o)))

    def state(self):
        s = self.policy.state()

        def g(h):
            return None if h is None else (h - 3) // 7

        return replace(s, g_l=g(s.g_l), g_r=g(s.g_r))


@pytest.mark.parametrize("name", NAMES)
def test_relabelling_handles(name):
    V, s, t = _input(name)
    base = _walk(V, s, t)
    other = _walk(V, s, t, policy=Relabelled(FunnelStrategy("oracle")))
    _check(base, other, lambda p: p)


@pytest.mark.parametrize("name", NAMES)
def test_translation(name):
    V, s, t = _input(name)
    dx, dy = Q(-7, 3), Q(5, 2)
    base = _walk(V, s, t)
    other = _walk([(x + dx, y + dy) for x, y in V], s, t)
    _check(base, other, lambda p: (p[0] + dx, p[1] + dy))


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("c", [Q(1, 4)])
def test_scaling_with_the_unit(name, c):
    V, s, t = _input(name)
    base = _walk(V, s, t)
    other = _walk([(c * x, c * y) for x, y in V], s, t, unit=c)
    _check(base, other, lambda p: (c * p[0], c * p[1]))


@pytest.mark.parametrize("name", NAMES)
def test_rotation(name):
    V, s, t = _input(name)
    co, si = Q(3, 5), Q(4, 5)
    base = _walk(V, s, t)
    other = _walk([(co * x - si * y, si * x + co * y) for x, y in V], s, t)
    _check(base, other, lambda p: (co * p[0] - si * p[1], si * p[0] + co * p[1]))


@pytest.mark.parametrize("name", NAMES)
def test_mirroring_swaps_the_first_side(name):
    V, s, t = _input(name)
    base = _walk(V, s, t, first="right")
    other = _walk([(-x, y) for x, y in V], s, t, first="left")
    _check(base, other, lambda p: (-p[0], p[1]))


@settings(max_examples=n_examples(3))
@given(zigzag_funnels(max_teeth=3), st.sampled_from(["mirror", "scale", "relabel"]))
def test_generated_walks_are_invariant(inst, transform):
    V = [tuple(Q(c) for c in v) for v in inst.vertices]
    s, t = inst.s, inst.t
    base = _walk(V, s, t)
    if not base.reached:  # an undecided walk says nothing about invariance
        return
    if transform == "mirror":
        _check(base, _walk([(-x, y) for x, y in V], s, t, first="left"),
               lambda p: (-p[0], p[1]))
    elif transform == "scale":
        _check(base, _walk([(2 * x, 2 * y) for x, y in V], s, t, unit=2),
               lambda p: (2 * p[0], 2 * p[1]))
    else:
        _check(base, _walk(V, s, t, policy=Relabelled(FunnelStrategy("oracle"))),
               lambda p: p)
