"""The walk parameters saved in an instance file (its optional ``walk`` object), for ``walk``
and ``certify``.

A counterexample saved by ``exactstreet search`` refutes its claim only with the parameters it
was found with (a step unit of 31 can refute what unit 1 does not), so the instance file
carries them (docs/format.md, "Walk parameters").  A command uses them for every option not
given on its command line; an explicit option overrides the file, and the command says which
parameters came from the file and which options overrode it.
"""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import InputError
from ..streets.formats import StreetInput

__all__ = ["WALK_KEYS", "apply_file_walk", "describe"]

#: The keys of an instance file's ``walk`` object: the parameters (``arrival`` when the
#: strategy has one) and ``claim``, the claim the walk refutes (informational).
WALK_KEYS = ("strategy", "reading", "unit", "eps", "first", "seed", "max_moves", "arrival",
             "claim")


def _value(key: str, v: Any, source: str) -> Any:
    """The option value (as the command line would give it) of the file's ``walk.<key>``."""
    if v is None:
        return None
    if key in ("unit", "eps"):
        if isinstance(v, bool) or not isinstance(v, (int, str)):
            raise InputError(f"{source}: walk.{key}: expected an exact number (an integer or a "
                             f"string such as \"3/2\"), got {v!r}", field=f"walk.{key}")
        return str(v)
    if key in ("seed", "max_moves"):
        if isinstance(v, bool) or not isinstance(v, int):
            raise InputError(f"{source}: walk.{key}: expected an integer, got {v!r}",
                             field=f"walk.{key}")
        return v
    if not isinstance(v, str):
        raise InputError(f"{source}: walk.{key}: expected a string, got {v!r}",
                         field=f"walk.{key}")
    return v


def apply_file_walk(args: argparse.Namespace, inp: StreetInput, defaults: dict[str, Any]
                    ) -> dict[str, Any]:
    """Fill every option of ``defaults`` (option name -> default; ``None`` in ``args`` means
    not given) from the file's ``walk`` object when it has it, else from the default.  Returns
    ``{"from_file": [...], "overridden": [...], "unused": [...]}`` (parameter names; ``unused``:
    keys of the file that this command has no option for), empty lists when the file has no
    ``walk``.  Raises :class:`InputError` naming ``walk.<key>`` for an unknown key or a
    value of the wrong type (the values themselves are checked by the command, as options)."""
    walk = inp.walk or {}
    for key in walk:
        if key not in WALK_KEYS:
            raise InputError(f"{inp.source}: walk.{key}: unknown key (known: "
                             f"{', '.join(WALK_KEYS)})", field=f"walk.{key}")
    from_file: list[str] = []
    overridden: list[str] = []
    for key, default in defaults.items():
        given = getattr(args, key, None)
        has = key in walk and walk[key] is not None
        if given is not None:
            if has and str(_value(key, walk[key], inp.source)) != str(given):
                overridden.append(key)
            continue
        if has:
            setattr(args, key, _value(key, walk[key], inp.source))
            from_file.append(key)
        else:
            setattr(args, key, default)
    # the file's draw does not apply to a strategy the command line changed, and an eps or
    # seed given on the command line replaces the file's other source of the draw
    for k in ("eps", "seed"):
        if k not in from_file:
            continue
        other = "seed" if k == "eps" else "eps"
        if getattr(args, "strategy", None) == "deterministic" or other in overridden or (
                other in defaults and other not in from_file
                and getattr(args, other, None) is not None
                and getattr(args, other) != defaults.get(other)):
            setattr(args, k, defaults[k])
            from_file.remove(k)
            overridden.append(k)
    unused = [k for k in walk if k not in defaults and k != "claim" and walk[k] is not None]
    return {"from_file": from_file, "overridden": overridden, "unused": unused}


def describe(used: dict[str, Any], args: argparse.Namespace) -> str | None:
    """One line saying which walk parameters came from the file, or ``None``."""
    if not any(used.values()):
        return None
    parts = []
    if used["from_file"]:
        parts.append("walk parameters from the file: " + ", ".join(
            f"{k} {getattr(args, k)}" for k in used["from_file"]))
    if used["overridden"]:
        parts.append("overridden on the command line: " + ", ".join(
            f"--{k.replace('_', '-')}" for k in used["overridden"]))
    if used["unused"]:
        parts.append("not used by this command: " + ", ".join(used["unused"]))
    return "; ".join(parts)
