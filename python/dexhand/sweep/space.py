"""The parameter space of a sweep: what each varied parameter ranges over, and the trials.

``--vary name=lo:hi`` uniform on [lo, hi); ``name=lo:hi:log`` log-uniform (lo, hi > 0);
``name=a,b,c`` a list (drawn uniformly in random trials, every value in a grid). A grid
(``grid=K``) takes K points over each range (linear, or geometric for log) and every
list value, and crosses them; random trials draw every parameter independently.

Each trial's draws and its simulator seed come from numpy's SeedSequence([seed, index]),
so trial i is the same whichever trials run with it, in whatever order.
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np


@dataclasses.dataclass(frozen=True)
class Dimension:
    """One varied parameter: kind "uniform", "log" (lo, hi) or "list" (values)."""

    name: str
    kind: str
    lo: float = math.nan
    hi: float = math.nan
    values: tuple = ()

    def draw(self, rng: np.random.Generator):
        if self.kind == "list":
            return self.values[int(rng.integers(len(self.values)))]
        u = float(rng.random())
        if self.kind == "log":
            return float(math.exp(math.log(self.lo) + u * (math.log(self.hi) - math.log(self.lo))))
        return float(self.lo + u * (self.hi - self.lo))

    def grid(self, k: int) -> list:
        if self.kind == "list":
            return list(self.values)
        if k < 1:
            raise ValueError(f"grid: need at least 1 point per range, got {k}")
        if k == 1:
            return [float(0.5 * (self.lo + self.hi))]
        if self.kind == "log":
            return [float(v) for v in np.geomspace(self.lo, self.hi, k)]
        return [float(v) for v in np.linspace(self.lo, self.hi, k)]

    def spec(self) -> str:
        if self.kind == "list":
            return f"{self.name}={','.join(str(v) for v in self.values)}"
        return f"{self.name}={self.lo!r}:{self.hi!r}" + (":log" if self.kind == "log" else "")


def _number(text: str, where: str):
    try:
        v = float(text)
    except ValueError:
        raise ValueError(f"{where}: {text!r} is not a number") from None
    if not math.isfinite(v):
        raise ValueError(f"{where}: {text!r} is not finite")
    return v


def _value(text: str):
    """A list entry: an int, a float, or else the string itself (e.g. an object name)."""
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    return text


def parse_vary(text: str) -> Dimension:
    """``name=lo:hi``, ``name=lo:hi:log`` or ``name=a,b,c`` (see the module doc)."""
    where = f"--vary {text!r}"
    name, eq, rng = text.partition("=")
    name = name.strip()
    if not eq or not name or not rng:
        raise ValueError(f"{where}: expected name=lo:hi, name=lo:hi:log or name=a,b,c")
    if ":" in rng:
        parts = rng.split(":")
        log = len(parts) == 3 and parts[2] == "log"
        if len(parts) != 2 and not log:
            raise ValueError(f"{where}: a range is lo:hi or lo:hi:log")
        lo, hi = _number(parts[0], where), _number(parts[1], where)
        if not lo < hi:
            raise ValueError(f"{where}: need lo < hi, got {lo} and {hi}")
        if log and lo <= 0:
            raise ValueError(f"{where}: a log-uniform range needs lo > 0, got {lo}")
        return Dimension(name, "log" if log else "uniform", lo, hi)
    values = tuple(_value(v.strip()) for v in rng.split(",") if v.strip())
    if not values:
        raise ValueError(f"{where}: empty list")
    return Dimension(name, "list", values=values)


def as_space(space) -> list[Dimension]:
    """A space from a list of Dimensions or --vary strings, or a dict name -> (lo, hi)
    (uniform), ("log", lo, hi), or a list of values."""
    if isinstance(space, dict):
        out = []
        for name, v in space.items():
            if isinstance(v, Dimension):
                out.append(v)
            elif isinstance(v, tuple) and len(v) == 3 and v[0] == "log":
                out.append(parse_vary(f"{name}={v[1]!r}:{v[2]!r}:log"))
            elif isinstance(v, tuple) and len(v) == 2:
                out.append(parse_vary(f"{name}={float(v[0])!r}:{float(v[1])!r}"))
            elif isinstance(v, (list, tuple)):
                out.append(Dimension(name, "list", values=tuple(v)))
            else:
                raise ValueError(f"space[{name!r}]: expected (lo, hi), ('log', lo, hi) or a "
                                 f"list, got {v!r}")
        space = out
    dims = [d if isinstance(d, Dimension) else parse_vary(d) for d in space]
    names = [d.name for d in dims]
    if len(set(names)) != len(names):
        raise ValueError(f"space: a parameter is varied twice: {names}")
    return dims


def trial_seed(seed: int, index: int) -> int:
    """The simulator seed of trial ``index`` of a sweep seeded ``seed`` (31 bits)."""
    return int(np.random.SeedSequence([int(seed), int(index), 1]).generate_state(1)[0] & 0x7FFFFFFF)


def make_trials(dims: list[Dimension], trials: int | None, seed: int,
                grid: int | None = None) -> list[dict]:
    """The trials' varied values, one dict per trial index: random (``trials`` of them)
    or the grid (``grid`` points per range; ``trials`` then must be None or the grid's
    size). The key "seed" is the trial's simulator seed unless "seed" itself is varied."""
    if grid is not None:
        points = list(itertools.product(*(d.grid(grid) for d in dims)))
        if trials is not None and trials != len(points):
            raise ValueError(f"grid: {grid} points per range give {len(points)} trials, "
                             f"not --trials {trials}")
        values = [dict(zip((d.name for d in dims), p)) for p in points]
    else:
        if trials is None or trials < 1:
            raise ValueError(f"random trials: need --trials N >= 1, got {trials}")
        values = []
        for i in range(trials):
            rng = np.random.default_rng(np.random.SeedSequence([int(seed), i]))
            values.append({d.name: d.draw(rng) for d in dims})
    for i, v in enumerate(values):
        v.setdefault("seed", trial_seed(seed, i))
    return values
