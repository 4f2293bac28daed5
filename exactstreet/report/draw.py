"""SVG pictures of polygons, visibility regions, gaps, pockets and critical lines.

The only module of exactstreet that turns exact numbers into floats, and only for the coordinates
of the picture: every decision (what is drawn, in which colour, with which label) is taken by the
caller from exact values before anything reaches this module.  A picture is a plain SVG 1.1
document; every element carries a ``class`` naming what it shows (``polygon``, ``chain-L``,
``chain-R``, ``visibility``, ``pocket``, ``gap``, ``gap-label``, ``window``, ``point``, ``s``,
``t``, ``critical-inflection``, ``critical-bitangent``, ``path``, ``stop``, ``shortest``),
so scripts and tests can find them.

The picture's ``y`` axis points up, as in the input: the page transform flips it.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any
from xml.sax.saxutils import escape, quoteattr

from ..geometry.polygon import Polygon
from ..streets.street import Street

__all__ = ["COLOURS", "Svg", "outline", "walk_picture"]

#: Colours by role (CSS colour names or hex), shared by the pictures of every command.
COLOURS = {
    "polygon": "#222222",
    "L": "#1f77b4",
    "R": "#d62728",
    "visibility": "#ffd54f",
    "pocket": "#9e9e9e",
    "gap-L": "#1f77b4",
    "gap-R": "#d62728",
    "point": "#000000",
    "s": "#2ca02c",
    "t": "#9467bd",
    "inflection": "#ff7f0e",
    "bitangent": "#17becf",
    "path": "#000000",
    "shortest": "#8c564b",
}


def _f(x: Any) -> float:
    """A drawing coordinate (display only: never compared, never fed back)."""
    return float(x)


class Svg:
    """An SVG canvas fitted to the bounding box of ``points`` (exact points, any number type).

    ``width`` is the size in pixels of the longer side (plus margins); the other follows the
    aspect ratio.  Sizes of
    markers and text are in pixels, independent of the polygon's scale.
    """

    def __init__(self, points: Iterable[Sequence[Any]], *, width: int = 640,
                 margin: int = 30, title: str | None = None) -> None:
        pts = [(_f(p[0]), _f(p[1])) for p in points]
        if not pts:
            raise ValueError("nothing to draw")
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        self._x0, self._y1 = min(xs), max(ys)
        span_x, span_y = max(xs) - self._x0, self._y1 - min(ys)
        # the longer side of the bounding box gets ``width - 2 * margin`` pixels
        self._scale = (width - 2 * margin) / (max(span_x, span_y) or 1.0)
        self._margin = margin
        self.width = int(round(2 * margin + span_x * self._scale))
        self.height = int(round(2 * margin + span_y * self._scale))
        self._title = title
        self._defs: list[str] = []
        self._body: list[str] = []

    # -- coordinates ------------------------------------------------------------------------

    def xy(self, p: Sequence[Any]) -> tuple[float, float]:
        """Page coordinates of an exact point (``y`` flipped)."""
        return (self._margin + (_f(p[0]) - self._x0) * self._scale,
                self._margin + (self._y1 - _f(p[1])) * self._scale)

    def _pts(self, pts: Iterable[Sequence[Any]]) -> str:
        return " ".join(f"{x:.3f},{y:.3f}" for x, y in map(self.xy, pts))

    @staticmethod
    def _attrs(cls: str, attrs: dict[str, Any]) -> str:
        items = {"class": cls, **{k.replace("_", "-"): v for k, v in attrs.items()}}
        return "".join(f" {k}={quoteattr(str(v))}" for k, v in items.items() if v is not None)

    # -- elements ---------------------------------------------------------------------------

    def hatch(self, ident: str, colour: str) -> str:
        """Define a diagonal hatching pattern; returns the ``fill`` value using it."""
        self._defs.append(
            f'<pattern id={quoteattr(ident)} patternUnits="userSpaceOnUse" width="8" height="8" '
            f'patternTransform="rotate(45)"><line x1="0" y1="0" x2="0" y2="8" '
            f'stroke={quoteattr(colour)} stroke-width="2"/></pattern>')
        return f"url(#{ident})"

    def polygon(self, pts: Iterable[Sequence[Any]], cls: str, **attrs: Any) -> None:
        self._body.append(f"<polygon{self._attrs(cls, attrs)} points=\"{self._pts(pts)}\"/>")

    def polyline(self, pts: Iterable[Sequence[Any]], cls: str, **attrs: Any) -> None:
        attrs.setdefault("fill", "none")
        self._body.append(f"<polyline{self._attrs(cls, attrs)} points=\"{self._pts(pts)}\"/>")

    def line(self, a: Sequence[Any], b: Sequence[Any], cls: str, **attrs: Any) -> None:
        (x1, y1), (x2, y2) = self.xy(a), self.xy(b)
        self._body.append(f'<line{self._attrs(cls, attrs)} x1="{x1:.3f}" y1="{y1:.3f}" '
                          f'x2="{x2:.3f}" y2="{y2:.3f}"/>')

    def circle(self, p: Sequence[Any], r: float, cls: str, **attrs: Any) -> None:
        x, y = self.xy(p)
        self._body.append(f'<circle{self._attrs(cls, attrs)} cx="{x:.3f}" cy="{y:.3f}" '
                          f'r="{r:.3f}"/>')

    def text(self, p: Sequence[Any], label: str, cls: str, *, dx: float = 6, dy: float = -6,
             **attrs: Any) -> None:
        x, y = self.xy(p)
        attrs.setdefault("font_size", 12)
        attrs.setdefault("font_family", "sans-serif")
        self._body.append(f'<text{self._attrs(cls, attrs)} x="{x + dx:.3f}" y="{y + dy:.3f}">'
                          f"{escape(label)}</text>")

    # -- output -----------------------------------------------------------------------------

    def render(self) -> str:
        """The complete SVG document."""
        head = (f'<?xml version="1.0" encoding="UTF-8"?>\n'
                f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" '
                f'width="{self.width}" height="{self.height}" '
                f'viewBox="0 0 {self.width} {self.height}">\n')
        parts = [head]
        if self._title:
            parts.append(f"<title>{escape(self._title)}</title>\n")
        parts.append('<rect class="background" x="0" y="0" width="100%" height="100%" '
                     'fill="white"/>\n')
        if self._defs:
            parts.append("<defs>" + "".join(self._defs) + "</defs>\n")
        parts.extend(line + "\n" for line in self._body)
        parts.append("</svg>\n")
        return "".join(parts)


def outline(svg: Svg, polygon: Polygon, s: int | None, t: int | None) -> None:
    """Draw ``polygon``: its chains ``R`` and ``L`` in two colours when ``s`` and ``t`` (input
    indices) are both given, else one outline; mark ``s`` and ``t`` when given."""
    V = polygon.vertices
    if s is not None and t is not None:
        street = Street.from_input(polygon, s, t)
        svg.polyline([V[k] for k in street.right_chain()], "chain-R", stroke=COLOURS["R"],
                     stroke_width=2.5)
        svg.polyline([V[k] for k in street.left_chain()], "chain-L", stroke=COLOURS["L"],
                     stroke_width=2.5)
    else:
        svg.polygon(V, "polygon", fill="none", stroke=COLOURS["polygon"], stroke_width=2)
    for key, idx in (("s", s), ("t", t)):
        if idx is not None:
            p = V[polygon.internal_index(idx)]
            svg.circle(p, 6, key, fill=COLOURS[key], stroke="none")
            svg.text(p, key, f"{key}-label", fill=COLOURS[key], font_weight="bold")


def walk_picture(polygon: Polygon, s: int | None, t: int | None, path: Sequence[Sequence[Any]],
                 shortest: Sequence[Sequence[Any]], *, title: str | None = None) -> str:
    """The SVG picture of a walk: the street, the shortest path (dashed, class ``shortest``),
    the robot's path (class ``path``) and its stops (class ``stop``, numbered in order).

    ``s``, ``t`` are input indices; ``path`` and ``shortest`` are exact points (algebraic
    coordinates are turned into floats here, for drawing only)."""
    svg = Svg(list(polygon.vertices), title=title)
    outline(svg, polygon, s, t)
    if len(shortest) >= 2:
        svg.polyline(shortest, "shortest", stroke=COLOURS["shortest"], stroke_width=2,
                     stroke_dasharray="6,4")
    if len(path) >= 2:
        svg.polyline(path, "path", stroke=COLOURS["path"], stroke_width=1.5)
    for i, p in enumerate(path[1:-1], start=1):
        svg.circle(p, 3, "stop", fill=COLOURS["path"], stroke="none")
        svg.text(p, str(i), "stop-label", fill=COLOURS["path"], font_size=9, dx=4, dy=-4)
    return svg.render()
