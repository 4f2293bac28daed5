"""``exactstreet walk FILE``: walk the paper's strategy from ``s`` to ``t`` and judge the walk.

Based on: Tabatabaei and Ghodsi, sections 3.1-3.3 (the deterministic and randomized funnel
strategies, Theorems 2 and 3); docs/design.md sections 2.7-2.10 (motion, strategies, shortest path,
ratios) and 3 (claim ids).  The walk is :func:`exactstreet.robot.simulate.simulate` with a
:class:`~exactstreet.policies.FunnelStrategy`; the verdicts are
:func:`exactstreet.claims.walk_verdicts` (``target-behind``, ``terminates``, ``update-rules`` for
the oracle reading or ``identify-<reading>`` otherwise, and ``det-ratio-9`` for the deterministic
strategy or the per-draw ``rand-ratio-5.33-draw`` for the randomized one).

Reports the path (every stop, exact), its length, the shortest path and its length, the ratio
(exact form and 15 certified decimals), each move with its command, stop reason, walked length
and events, and the verdicts.  ``--scale-sweep`` walks the street scaled by ``2^k``,
``k = -6 .. 6``, with the unit fixed, and reports the ratios: the paper's bound rests on the
doubling line search, whose ratio 9 holds only for targets at least one unit away, so the sweep
shows how the ratio depends on the street's size relative to the step unit.

Exit codes (``docs/cli.md``): 0 the walk reached ``t`` and no claim is refuted or undecided;
1 a claim is refuted (with ``--scale-sweep``, also a deterministic walk of a scaled street above
9), or the input is not a street for ``(s, t)`` (the paper's claims are about streets: nothing is
walked); 2 bad input; 3 otherwise when something is not decided: ``t`` not reached (after
``--max-moves``, an exact predicate beyond the budget, a change the world could not explain, a
lost robot), a claim undecided, or a scale of the sweep not reached; the reason is printed in
full (standard error).  JSON keys are listed in ``docs/cli-walk.md``.

Exact forms: rationals as ``"p/q"``; algebraic numbers as the expression text of
:mod:`exactstreet.numbers.algebraic` written out as a tree, cut at :data:`EXACT_TEXT_LIMIT`
characters (then ``exact_complete`` is ``false``; the moves' walked lengths and vertices still
determine every point exactly).
"""

from __future__ import annotations

import argparse
from fractions import Fraction
from typing import Any

from ..errors import InputError
from ..geometry.polygon import Polygon
from ..numbers.algebraic.real import sign, to_decimal
from ..numbers.exact_text import canonical, construction_text
from ..numbers.rational import Q, parse_rational, rational_to_str
from ..paper import DETERMINISTIC_BOUND, DETERMINISTIC_BOUND_TEXT
from ..streets.formats import StreetInput, input_vertices
from ..streets.street import Street, decide_street
from .common import (
    EXIT_NOT_STREET,
    EXIT_UNDECIDED,
    add_input_arguments,
    emit_json,
    exit_code,
    input_header,
    integer,
    load_input,
    report_undecided,
)

__all__ = ["DIGITS", "EXACT_TEXT_LIMIT", "SWEEP", "WalkOptions", "build_policy", "number_json",
           "draw_walk_svg", "exact_text", "register", "run", "scale_sweep", "scaled_street",
           "walk_json", "walk_street"]

#: Certified decimal places of every printed number.
DIGITS = 15
#: Characters of an algebraic number's expression text kept in the exact form.
EXACT_TEXT_LIMIT = 100_000
#: The exponents ``k`` of the scale sweep (the street scaled by ``2^k``, the unit fixed).
SWEEP = tuple(range(-6, 7))


def register(sub: Any) -> None:
    p = sub.add_parser(
        "walk", help="walk the paper's strategy from s to t; path, ratio and claim verdicts",
        description="Walk the deterministic or randomized funnel strategy of Tabatabaei and "
                    "Ghodsi from s to t, exactly, and report the path, its length, the shortest "
                    "path, the ratio and the verdicts of the per-walk claims.")
    add_input_arguments(p)
    # defaults None: an option not given takes the input file's walk parameters, if any
    p.add_argument("--strategy", choices=("deterministic", "randomized"),
                   default=None, help="default: deterministic (or the file's walk.strategy)")
    p.add_argument("--reading", default=None, metavar="NAME",
                   help="how the robot names g_l, g_r: oracle (ground truth, default), scan, "
                        "adjacent")
    p.add_argument("--first", choices=("right", "left"), default=None,
                   help="side of the odd funnel stages (deterministic, or randomized with "
                        "--eps); default right")
    p.add_argument("--eps", default=None, metavar="Q",
                   help="randomized: an exact eps in [0, 1) for every funnel (steps of "
                        "u*2^eps, an algebraic number); default: drawn with --seed")
    p.add_argument("--seed", type=integer, default=None, metavar="N",
                   help="randomized: seed of the draw of 2^eps and the coin (default 0)")
    p.add_argument("--unit", default=None, metavar="Q", help="step unit u, an exact positive "
                                                            "rational (default 1)")
    p.add_argument("--max-moves", type=integer, default=None, metavar="N",
                   help="stop undecided after N moves (default 200)")
    p.add_argument("--arrival", choices=("rules", "restart"), default=None,
                   help="at the reached vertex of the gap walked toward: the paper's rules 1-3 "
                        "(default; the stage goes on) or the variant 'restart' (roles named "
                        "again by the reading, a new funnel); docs/policies.md")
    p.add_argument("--scale-sweep", action="store_true",
                   help="also walk the street scaled by 2^k, k = -6..6, unit fixed")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--construction", action="store_true",
                   help="print exact values as the expressions the walk built, not simplified")
    p.add_argument("--svg", metavar="OUT", default=None, help="also draw the walk into OUT")
    p.set_defaults(func=run)


# -- options -------------------------------------------------------------------------------


class WalkOptions:
    """The strategy's parameters as given on the command line, validated."""

    def __init__(self, *, strategy: str = "deterministic", reading: str = "oracle",
                 first: str = "right", eps: Any = None, seed: int | None = None,
                 unit: Any = 1, max_moves: int = 200, arrival: str = "rules") -> None:
        from ..policies import READINGS

        if reading not in READINGS:
            raise InputError(f"--reading: unknown reading {reading!r}; known: "
                             f"{', '.join(sorted(READINGS))}", field="--reading")
        self.randomized = strategy == "randomized"
        if not self.randomized:
            for name, value in (("--eps", eps), ("--seed", seed)):
                if value is not None:
                    raise InputError(f"{name} is for --strategy randomized", field=name)
        if eps is not None and seed is not None:
            raise InputError("give --eps or --seed, not both", field="--seed")
        self.eps = None if eps is None else Fraction(int(Q(eps).numerator),
                                                     int(Q(eps).denominator))
        if self.eps is not None and not 0 <= self.eps < 1:
            raise InputError(f"--eps must lie in [0, 1), got {self.eps}", field="--eps")
        self.seed = 0 if self.randomized and self.eps is None and seed is None else seed
        self.strategy, self.reading, self.first = strategy, reading, first
        self.unit = Q(unit)
        if self.unit <= 0:
            raise InputError(f"--unit must be positive, got {rational_to_str(self.unit)}",
                             field="--unit")
        if max_moves < 1:
            raise InputError(f"--max-moves must be at least 1, got {max_moves}",
                             field="--max-moves")
        self.max_moves = max_moves
        if arrival not in ("rules", "restart"):
            raise InputError(f"--arrival must be rules or restart, got {arrival!r}",
                             field="--arrival")
        self.arrival = arrival

    def describe(self) -> dict[str, Any]:
        out: dict[str, Any] = {"strategy": self.strategy, "reading": self.reading,
                               "unit": rational_to_str(self.unit), "max_moves": self.max_moves,
                               "arrival": self.arrival}
        if self.randomized:
            if self.eps is not None:
                out["eps"] = f"{self.eps.numerator}/{self.eps.denominator}" \
                    if self.eps.denominator != 1 else str(self.eps.numerator)
                out["first"] = self.first
            else:
                out["seed"] = self.seed
        else:
            out["first"] = self.first
        return out


def build_policy(opts: WalkOptions) -> Any:
    """A fresh :class:`~exactstreet.policies.FunnelStrategy` for ``opts``."""
    from ..policies import FunnelStrategy

    if not opts.randomized:
        return FunnelStrategy(opts.reading, first=opts.first,  # type: ignore[arg-type]
                              arrival=opts.arrival)  # type: ignore[arg-type]
    if opts.eps is not None:
        return FunnelStrategy(opts.reading, randomized=True, eps=opts.eps,
                              first=opts.first, arrival=opts.arrival)  # type: ignore[arg-type]
    return FunnelStrategy(opts.reading, randomized=True, seed=opts.seed,
                          arrival=opts.arrival)  # type: ignore[arg-type]


def walk_street(street: Street, opts: WalkOptions) -> Any:
    """The exact walk of ``opts``'s strategy on ``street``
    (:func:`exactstreet.robot.simulate.simulate`); the oracle reading gets the ground truth."""
    from ..robot.simulate import simulate

    return simulate(street, build_policy(opts), unit=opts.unit, max_moves=opts.max_moves,
                    oracle=opts.reading == "oracle")


# -- numbers -------------------------------------------------------------------------------


#: ``--construction``: print the expression trees as built, not their canonical forms.
SHOW = {"construction": False}


def _exact(x: Any) -> Any:
    # canonical forms: docs/exact-text.md (exactstreet.numbers.exact_text)
    if SHOW["construction"]:
        return construction_text(x, EXACT_TEXT_LIMIT)
    return canonical(x)


def exact_text(x: Any, /) -> tuple[str, bool]:
    """The exact form of ``x`` and whether it is complete (not cut at the limit)."""
    t = _exact(x)
    return t.text, t.complete


def number_json(x: Any, /) -> dict[str, Any]:
    """``{"exact": ..., "decimal": ...}``, plus ``exact_form`` (and the fields of
    :meth:`exactstreet.numbers.exact_text.ExactText.json`) when ``x`` is not rational."""
    t = _exact(x)
    out: dict[str, Any] = {"exact": t.text, "decimal": to_decimal(x, DIGITS)}
    if t.form != "rational":
        out.update({k: v for k, v in t.json().items() if k != "exact"})
    return out


def _point_json(p: Any) -> list[dict[str, Any]]:
    return [number_json(p[0]), number_json(p[1])]


def _point_text(p: Any) -> str:
    exact = [exact_text(c) for c in p]
    if all(ok and len(t) <= 40 for t, ok in exact):
        return f"({exact[0][0]}, {exact[1][0]})"
    return f"~({to_decimal(p[0], 12)}, {to_decimal(p[1], 12)})"


# -- the report ----------------------------------------------------------------------------


def _verdicts(walk: Any, opts: WalkOptions) -> list[Any]:
    from ..claims.verdicts import walk_verdicts

    return walk_verdicts(walk, reading=opts.reading, randomized=opts.randomized)


def _command_json(cmd: Any, P: Polygon, toward: int | None) -> dict[str, Any]:
    from ..robot.sensor import MoveToTarget

    if isinstance(cmd, MoveToTarget):
        return {"kind": "to-target", "toward": None if toward is None else P.input_index(toward)}
    out: dict[str, Any] = {"kind": "toward-gap",
                           "toward": None if toward is None else P.input_index(toward),
                           "length": None if cmd.length is None else str(cmd.length),
                           "resume": bool(cmd.resume)}
    if cmd.factor is not None:
        out["factor"] = str(cmd.factor)
    elif cmd.eps:
        out["eps"] = str(cmd.eps)
    return out


def _events_json(walk: Any) -> list[dict[str, Any]]:
    P = walk.street.polygon
    rows = []
    for i, step in enumerate(walk.steps):
        for e in step.record.events:
            rows.append({"move": i + 1, "kind": e.kind,
                         "vertices": [P.input_index(v) for v in e.vertices],
                         "at": _point_json(e.point)})
    return rows


def _pair(P: Polygon, pair: tuple[int | None, int | None]) -> dict[str, int | None]:
    return {"g_l": None if pair[0] is None else P.input_index(pair[0]),
            "g_r": None if pair[1] is None else P.input_index(pair[1])}


def walk_json(inp: StreetInput, walk: Any, opts: WalkOptions, verdicts: list[Any]
              ) -> dict[str, Any]:
    """The ``--json`` object (keys in ``docs/cli-walk.md``)."""
    P = walk.street.polygon
    moves = []
    for i, step in enumerate(walk.steps):
        r = step.record
        moves.append({"move": i + 1, "command": _command_json(r.command, P, r.toward),
                      "stop": r.reason, "at": _point_json(r.stop),
                      "walked": number_json(r.length),
                      "before": _pair(P, step.policy_before),
                      "after": _pair(P, step.policy_after)})
    return {
        **input_header(inp),
        "street": True,
        "s": inp.s,
        "t": inp.t,
        **opts.describe(),
        "policy": walk.policy,
        "outcome": walk.outcome,
        "reached": walk.reached,
        "n_moves": len(walk.steps),
        "start": _pair(P, walk.start_policy),
        "path": [_point_json(p) for p in walk.path],
        "path_length": number_json(walk.length),
        "shortest_path": [{"vertex": P.input_index(k), "point": _point_json(P.vertices[k])}
                          for k in walk.shortest],
        "shortest_length": number_json(walk.shortest_length),
        "ratio": None if walk.ratio is None else number_json(walk.ratio),
        "moves": moves,
        "events": _events_json(walk),
        "claims": [{"claim": v.claim, "status": v.status, "detail": v.detail,
                    "figures": dict(v.figures)} for v in verdicts],
    }


def _text(inp: StreetInput, walk: Any, opts: WalkOptions, verdicts: list[Any]) -> list[str]:
    P = walk.street.polygon
    where = inp.source if inp.name is None or inp.name in inp.source else \
        f"{inp.name} ({inp.source})"
    lines = [f"{where}: {P.n} vertices, s = {inp.s}, t = {inp.t}"]
    params = ", ".join(f"{k} {v}" for k, v in opts.describe().items() if k != "strategy")
    lines.append(f"walk: {walk.policy} ({params}): {walk.outcome} after {len(walk.steps)} "
                 f"move{'s' * (len(walk.steps) != 1)}")
    lines.append(f"  start at s {_point_text(walk.path[0])}: "
                 + _gl_gr(P, walk.start_policy))
    for i, step in enumerate(walk.steps):
        r = step.record
        c = _command_json(r.command, P, r.toward)
        if c["kind"] == "to-target":
            what = f"to t (vertex {c['toward']})"
        else:
            amount = "until an event" if c["length"] is None and not c["resume"] else \
                ("the rest of the stage" if c["resume"] else
                 f"{c['length']} unit{'s' * (c['length'] != '1')}")
            scale = f" x {c['factor']}" if "factor" in c else (
                f" x 2^{c['eps']}" if "eps" in c else "")
            what = f"toward vertex {c['toward']}, {amount}{scale}"
        ev = "; ".join(f"{e.kind} {[P.input_index(v) for v in e.vertices]}"
                       for e in r.events) or "no event"
        lines.append(f"  {i + 1}. {what}: {r.reason} at {_point_text(r.stop)}, walked "
                     f"{to_decimal(r.length, 6)}; {ev}; then {_gl_gr(P, step.policy_after)}")
    lines.append(f"path length: {to_decimal(walk.length, DIGITS)}")
    sp = ", ".join(str(P.input_index(k)) for k in walk.shortest)
    lines.append(f"shortest path: vertices {sp}; length {to_decimal(walk.shortest_length, DIGITS)}"
                 f" = {exact_text(walk.shortest_length)[0][:200]}")
    if walk.ratio is None:
        lines.append("ratio: none (t not reached)")
    else:
        text, complete = exact_text(walk.ratio)
        form = text if complete and len(text) <= 200 else \
            f"an expression of {len(text)}{'+' * (not complete)} characters (see --json)"
        lines.append(f"ratio: {to_decimal(walk.ratio, DIGITS)} (exact: {form})")
    lines.append("claims:")
    for v in verdicts:
        lines.append(f"  {v.claim}: {v.status} - {v.detail}")
    return lines


def _gl_gr(P: Polygon, pair: tuple[int | None, int | None]) -> str:
    d = _pair(P, pair)
    return f"g_l = {d['g_l'] if d['g_l'] is not None else '-'}, " \
           f"g_r = {d['g_r'] if d['g_r'] is not None else '-'}"


# -- the scale sweep -----------------------------------------------------------------------


def scaled_street(inp: StreetInput, factor: Any) -> Street:
    """The street of ``inp`` with every coordinate multiplied by the rational ``factor``."""
    V = [(Q(x) * factor, Q(y) * factor) for x, y in input_vertices(inp.polygon)]
    return Street.from_input(Polygon.from_points(V), inp.s, inp.t)  # type: ignore[arg-type]


def scale_sweep(inp: StreetInput, opts: WalkOptions, ks: tuple[int, ...] | None = None
                ) -> list[dict[str, Any]]:
    """For each ``k`` (default :data:`SWEEP`): the walk on the street scaled by ``2^k`` (unit
    fixed) — outcome, moves, ratio and the exact comparison of the ratio with 9."""
    rows = []
    for k in SWEEP if ks is None else ks:
        factor = Q(2) ** k
        walk = walk_street(scaled_street(inp, factor), opts)
        row: dict[str, Any] = {"k": k, "scale": rational_to_str(factor),
                               "outcome": walk.outcome, "n_moves": len(walk.steps),
                               "ratio": None, "above_9": None}
        if walk.ratio is not None:
            row["ratio"] = number_json(walk.ratio)
            row["above_9"] = sign(walk.ratio - DETERMINISTIC_BOUND) > 0
        rows.append(row)
    return rows


def _sweep_text(rows: list[dict[str, Any]]) -> list[str]:
    lines = ["scale sweep (street scaled by 2^k, unit fixed):"]
    for r in rows:
        ratio = "-" if r["ratio"] is None else r["ratio"]["decimal"]
        flag = f"  > {DETERMINISTIC_BOUND_TEXT}" if r["above_9"] else ""
        lines.append(f"  k = {r['k']:>2} (x {r['scale']}): ratio {ratio}, {r['n_moves']} moves, "
                     f"{r['outcome']}{flag}")
    return lines


# -- picture -------------------------------------------------------------------------------


def draw_walk_svg(inp: StreetInput, walk: Any) -> str:
    from ..report.draw import walk_picture

    P = walk.street.polygon
    return walk_picture(P, inp.s, inp.t, walk.path, [P.vertices[k] for k in walk.shortest],
                        title=f"exactstreet walk {inp.label}: {walk.policy}")


# -- run -----------------------------------------------------------------------------------


def _options(args: argparse.Namespace) -> WalkOptions:
    eps = None if args.eps is None else parse_rational(args.eps, "--eps")
    unit = parse_rational(args.unit, "--unit")
    return WalkOptions(strategy=args.strategy, reading=args.reading, first=args.first,
                       eps=eps, seed=args.seed, unit=unit, max_moves=args.max_moves,
                       arrival=getattr(args, "arrival", None) or "rules")


#: The walk options and their defaults; an option not given takes the input file's
#: ``walk.<option>`` first (a saved counterexample reproduces its walk, docs/format.md).
OPTION_DEFAULTS = {"strategy": "deterministic", "reading": "oracle", "first": "right",
                   "eps": None, "seed": None, "unit": "1", "max_moves": 200,
                   "arrival": "rules"}


def run(args: argparse.Namespace) -> int:
    from .see import check_svg, write_svg
    from .walkfile import apply_file_walk, describe

    check_svg(args)
    inp = load_input(args.file, fmt=args.format, s=args.s, t=args.t)
    used = apply_file_walk(args, inp, OPTION_DEFAULTS)
    opts = _options(args)
    SHOW["construction"] = bool(getattr(args, "construction", False))
    note = describe(used, args)
    street = inp.street()
    decision = decide_street(street)
    if not decision.street:
        if args.json:
            emit_json({**input_header(inp), "street": False, "s": inp.s, "t": inp.t,
                       "reason": decision.reason})
        else:
            print(f"{inp.label}: not a street for s = {inp.s}, t = {inp.t}: {decision.reason}; "
                  "the paper's claims are about streets, nothing walked")
        return EXIT_NOT_STREET
    walk = walk_street(street, opts)
    verdicts = _verdicts(walk, opts)
    sweep = scale_sweep(inp, opts) if args.scale_sweep else None
    if args.svg is not None:
        write_svg(args.svg, draw_walk_svg(inp, walk))
    if args.json:
        out = walk_json(inp, walk, opts, verdicts)
        out["walk_params_from_file"] = used
        if sweep is not None:
            out["scale_sweep"] = sweep
        emit_json(out)
    else:
        if note:
            print(note)
        for line in _text(inp, walk, opts, verdicts):
            print(line)
        if sweep is not None:
            for line in _sweep_text(sweep):
                print(line)
        if args.svg is not None:
            print(f"picture written to {args.svg}")
    return _exit(walk, opts, verdicts, sweep)


def _not_decided(walk: Any, verdicts: list[Any], sweep: list[dict[str, Any]] | None
                 ) -> list[str]:
    """Why the walk's result is not complete, one reason each, in full."""
    why = []
    if not walk.reached:
        moves = f"{len(walk.steps)} move{'s' * (len(walk.steps) != 1)}"
        why.append(f"t not reached after {moves} (the --max-moves limit)"
                   if walk.outcome == "max-moves" else
                   f"t not reached: the walk ended {walk.outcome} after {moves}")
    why += [f"{v.claim}: {v.detail}" for v in verdicts if v.status == "undecided"]
    why += [f"scale 2^{r['k']}: t not reached: {r['outcome']}" for r in sweep or ()
            if r["outcome"] != "reached"]
    return why


def _exit(walk: Any, opts: WalkOptions, verdicts: list[Any],
          sweep: list[dict[str, Any]] | None) -> int:
    """The exit code (module docstring); the reasons of a 3 go to standard error."""
    statuses = [v.status for v in verdicts]
    # a deterministic walk above 9 at another scale refutes det-ratio-9 on that street
    statuses += ["refuted" for r in sweep or () if r["above_9"] and not opts.randomized]
    why = _not_decided(walk, verdicts, sweep)
    code = exit_code(statuses, complete=not why)
    if code == EXIT_UNDECIDED:
        for reason in why:
            report_undecided(reason)
    return code

