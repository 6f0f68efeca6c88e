"""What a sweep's table says: the success rate with its confidence interval, per varied
parameter the boundary between success and failure, the worst trials, and a map of the
outcomes over one or two parameters.

Success is the task's own ``completed`` (a trial that raised or timed out counts as a
failure of the sweep and is reported apart).
"""

from __future__ import annotations

import math
from pathlib import Path

OUTCOME_COLORS = {"held": "tab:green", "slid": "tab:orange", "missed": "tab:olive",
                  "dropped": "tab:red", "error": "black", "timeout": "tab:gray"}


#: Failed outcomes, worst first, for the summary's "worst trials" (any other failed
#: outcome comes after these; completed trials after all failures).
WORST_FIRST = {"error": 0, "timeout": 1, "dropped": 2, "slid": 3, "missed": 4}


def wilson_interval(k: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """Wilson score interval for k successes in n trials (95 % by default; Wilson 1927,
    as in Brown, Cai and DasGupta 2001, eq. 4). (0, 1) for n = 0."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def _rows(table) -> list[dict]:
    """A pyarrow Table, a pandas DataFrame or a list of row dicts, as row dicts."""
    if isinstance(table, list):
        return table
    return table.to_pylist() if hasattr(table, "to_pylist") else table.to_dict("records")


def _success(r: dict) -> bool:
    return r.get("status") == "ok" and bool(r.get("completed"))


def _outcome(r: dict) -> str:
    return r["status"] if r.get("status") != "ok" else str(r.get("outcome") or "dropped")


def boundary(rows: list[dict], name: str) -> dict | None:
    """The threshold on parameter ``name`` that best splits successes from failures (a
    decision stump: success when x <= t, or when x >= t, whichever classifies more
    trials right); its accuracy says how sharp the boundary is (1: no trial on the wrong
    side). None for a parameter that is not numeric or has one value, or when every
    trial succeeded or every one failed (no boundary inside the range)."""
    pts = [(r[f"param_{name}"], _success(r)) for r in rows
           if isinstance(r.get(f"param_{name}"), (int, float))]
    xs = sorted({x for x, _ in pts})
    if len(xs) < 2 or len({s for _, s in pts}) < 2:
        return None
    best = None
    cuts = [0.5 * (a + b) for a, b in zip(xs, xs[1:])]
    for t in cuts:
        below = sum(s == (x <= t) for x, s in pts)   # success below t
        above = len(pts) - below                     # success above t
        for right, side in ((below, "<="), (above, ">=")):
            if best is None or right > best[0]:
                best = (right, side, t)
    right, side, t = best
    return {"parameter": name, "threshold": t, "success_when": side,
            "accuracy": right / len(pts), "n": len(pts)}


def summarize(table, task: str | None = None, worst: int = 5) -> dict:
    """Counts, the success rate with its 95 % Wilson interval, the boundary per varied
    parameter, and the ``worst`` trials: by outcome (WORST_FIRST: errors, timeouts,
    dropped, slid, missed, then completed), and among completed trials by
    max_force_ratio, highest first (the one nearest to slipping). Failed trials keep
    trial order within their outcome: a dropped object's max_force_ratio (|f_t|/f_n
    with f_n near 0, 1e4 and more) says nothing about how bad the drop was."""
    rows = _rows(table)
    n = len(rows)
    k = sum(_success(r) for r in rows)
    lo, hi = wilson_interval(k, n)
    outcomes: dict[str, int] = {}
    for r in rows:
        outcomes[_outcome(r)] = outcomes.get(_outcome(r), 0) + 1
    params = [c[len("param_"):] for c in (rows[0] if rows else {}) if c.startswith("param_")]
    varied = [p for p in params if len({repr(r[f"param_{p}"]) for r in rows}) > 1 and p != "seed"]

    def badness(r):
        outcome = _outcome(r)
        if not _success(r):
            return (WORST_FIRST.get(outcome, len(WORST_FIRST)), 0.0, r["trial"])
        ratio = r.get("max_force_ratio")
        ratio = ratio if isinstance(ratio, (int, float)) and math.isfinite(ratio) else math.inf
        return (len(WORST_FIRST) + 1, -ratio, r["trial"])

    worst_rows = sorted(rows, key=badness)[:worst]
    return {"task": task or (rows[0].get("task") if rows else None), "trials": n,
            "succeeded": k, "rate": k / n if n else math.nan, "ci95": (lo, hi),
            "outcomes": outcomes, "errors": sum(r["status"] == "error" for r in rows),
            "timeouts": sum(r["status"] == "timeout" for r in rows),
            "boundaries": [b for b in (boundary(rows, p) for p in varied) if b is not None],
            "worst": [{"trial": r["trial"], "outcome": _outcome(r), "error": r.get("error", ""),
                       "missed": r.get("missed") or "",
                       "max_force_ratio": r.get("max_force_ratio"), "command": r["command"]}
                      for r in worst_rows],
            "varied": varied}


def summary_lines(s: dict) -> list[str]:
    """The summary as the lines ``dexhand sweep`` prints."""
    lo, hi = s["ci95"]
    out = [f"sweep {s['task']}: {s['succeeded']}/{s['trials']} completed = "
           f"{100 * s['rate']:.1f} % (95 % Wilson interval {100 * lo:.1f}-{100 * hi:.1f} %); "
           f"{s['errors']} errors, {s['timeouts']} timeouts",
           "  outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(s["outcomes"].items()))]
    for b in s["boundaries"]:
        out.append(f"  boundary on {b['parameter']}: success when {b['parameter']} "
                   f"{b['success_when']} {b['threshold']:.4g} ({100 * b['accuracy']:.0f} % of "
                   f"{b['n']} trials on their side)")
    out.append("  worst trials:")
    for w in s["worst"]:
        why = w["error"] or w.get("missed") or (
            f"max |f_t|/f_n {w['max_force_ratio']:.3g}" if w["outcome"] == "held"
            and isinstance(w["max_force_ratio"], (int, float)) else w["outcome"])
        out.append(f"    #{w['trial']} {w['outcome']} ({why[:120]}): {w['command']}")
    return out


def plot_map(table, path: str | Path, params: list[str] | None = None) -> Path:
    """The outcome of every trial over one or two varied parameters (held / slid / missed
    / dropped / error as colours, as seed 000's constraint-state maps); with one
    parameter, the success rate in bins under the points."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    rows = _rows(table)
    s = summarize(table)
    params = params or s["varied"][:2]
    numeric = [p for p in params if all(isinstance(r[f"param_{p}"], (int, float)) for r in rows)]
    if not numeric:
        raise ValueError(f"plot: no numeric varied parameter among {params}")
    params = numeric[:2]
    path = Path(path)
    fig, ax = plt.subplots(figsize=(6.5, 5))
    x = np.array([r[f"param_{params[0]}"] for r in rows], dtype=float)
    if len(params) == 2:
        y = np.array([r[f"param_{params[1]}"] for r in rows], dtype=float)
    else:
        rng = np.random.default_rng(0)  # jitter for legibility only
        y = np.array([float(_success(r)) for r in rows]) + rng.uniform(-0.08, 0.08, len(rows))
    kinds = [_outcome(r) for r in rows]
    for kind, color in OUTCOME_COLORS.items():
        m = np.array([k == kind for k in kinds])
        if m.any():
            ax.scatter(x[m], y[m], c=color, s=28, label=f"{kind} ({int(m.sum())})",
                       marker="x" if kind in ("error", "timeout") else "o", edgecolors="none")
    ax.set_xlabel(params[0])
    if len(params) == 2:
        ax.set_ylabel(params[1])
    else:
        edges = np.linspace(x.min(), x.max(), 9)
        idx = np.clip(np.digitize(x, edges) - 1, 0, len(edges) - 2)
        succ = np.array([_success(r) for r in rows])
        rate = [succ[idx == b].mean() if (idx == b).any() else np.nan for b in range(len(edges) - 1)]
        ax.step(edges[:-1], rate, where="post", color="k", lw=1, label="success rate (bins)")
        ax.set_ylabel("completed (1) or not (0), jittered; success rate")
    lo, hi = s["ci95"]
    ax.set_title(f"{s['task']}: {100 * s['rate']:.0f} % completed "
                 f"(95 % CI {100 * lo:.0f}-{100 * hi:.0f} %), {s['trials']} trials", fontsize=10)
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
