"""Run a task over many trials on Ray and collect one row per trial.

Ray does the scheduling, the transport and the process management: each trial is a Ray
task (``max_retries=0``: a trial that fails is recorded, not rerun); a trial over its
time limit is cancelled with ``ray.cancel(force=True)``, which kills its worker process
(Ray starts another). At most one trial per worker is in flight, so a trial's time limit
counts from about when it starts.

Rows are appended to a journal (``<out>.journal.jsonl``, one JSON line per finished
trial, flushed and fsynced) as they finish; the table (Parquet or CSV, by the file's
suffix) is written from the journal at the end and every ``checkpoint_s`` seconds.
``resume`` reads the journal (or, without one, the table) and skips the trials in it;
a killed sweep loses at most the trials that were running.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from pathlib import Path

from .space import as_space, make_trials

#: Columns every row has (the task's summary keys follow, then the parameters as param_<name>).
ROW_KEYS = ("trial", "status", "error", "wall_s", "command")


def _run_trial(task: str, params: dict) -> dict:
    """One trial in a worker: the task's summary dict plus its wall time (s)."""
    from dexhand.tasks import get_task

    t0 = time.perf_counter()
    d = get_task(task).summary(**params)
    d["wall_s"] = time.perf_counter() - t0
    return d


def _clean(v):
    """JSON-able and Parquet-able: numpy scalars to Python, NaN kept as float."""
    if hasattr(v, "item"):
        v = v.item()
    return v


def _make_row(index: int, params: dict, command: str, status: str, error: str,
              summary: dict | None) -> dict:
    row = {"trial": index, "status": status, "error": error,
           "wall_s": math.nan, "command": command}
    if summary is not None:
        row["wall_s"] = float(summary.pop("wall_s", math.nan))
        row.update({k: _clean(v) for k, v in summary.items()})
    row.update({f"param_{k}": _clean(v) for k, v in params.items()})
    return row


class Journal:
    """The rows as JSON lines: a header line with the sweep's definition, then one row a
    line. A torn last line (a kill mid-write) is ignored on reading."""

    def __init__(self, path: Path, header: dict, resume: bool):
        self.path = path
        self.rows: dict[int, dict] = {}
        if path.exists() and resume:
            lines = path.read_text().splitlines()
            if lines:
                try:
                    old = json.loads(lines[0]).get("sweep")
                except json.JSONDecodeError:
                    old = None
                if old != header:
                    raise ValueError(f"--resume: {path} was written by another sweep "
                                     f"({old}), not this one ({header})")
            for line in lines[1:]:
                try:
                    row = json.loads(line)
                except json.JSONDecodeError:
                    continue  # torn by a kill
                self.rows[int(row["trial"])] = row
            self._f = path.open("a")
            if not lines:
                self._write({"sweep": header})
        else:
            path.parent.mkdir(parents=True, exist_ok=True)
            self._f = path.open("w")
            self._write({"sweep": header})

    def _write(self, obj: dict) -> None:
        self._f.write(json.dumps(obj) + "\n")
        self._f.flush()
        os.fsync(self._f.fileno())

    def add(self, row: dict) -> None:
        self.rows[row["trial"]] = row
        self._write(row)

    def close(self) -> None:
        self._f.close()


def rows_to_table(rows: list[dict]):
    """A pyarrow Table of the rows in trial order (columns: ROW_KEYS, the summary keys in
    first-seen order, the parameters)."""
    import pyarrow as pa

    rows = sorted(rows, key=lambda r: r["trial"])
    cols: list[str] = list(ROW_KEYS)
    for r in rows:
        cols += [k for k in r if k not in cols and not k.startswith("param_")]
    for r in rows:
        cols += [k for k in r if k not in cols]
    data = {c: [r.get(c) for r in rows] for c in cols}
    return pa.table({c: pa.array(v) if any(x is not None for x in v) else pa.nulls(len(v))
                     for c, v in data.items()})


def write_table(table, path: Path) -> None:
    """Parquet for .parquet, CSV for .csv (written to a temporary file, then renamed)."""
    tmp = path.with_name(path.name + ".tmp")
    if path.suffix == ".parquet":
        import pyarrow.parquet as pq

        pq.write_table(table, tmp)
    elif path.suffix == ".csv":
        import pyarrow.csv as pcsv

        pcsv.write_csv(table, tmp)
    else:
        raise ValueError(f"results file {path}: the name must end in .parquet or .csv")
    os.replace(tmp, path)


def read_table(path: str | Path):
    """A results table written by run() (Parquet or CSV)."""
    path = Path(path)
    if path.suffix == ".parquet":
        import pyarrow.parquet as pq

        return pq.read_table(path)
    import pyarrow.csv as pcsv

    return pcsv.read_csv(path)


class Progress:
    """One line: trials done, failed, rate, time left (to stderr; rewritten on a tty,
    else printed every ``every`` s)."""

    def __init__(self, total: int, done: int, enabled: bool, every: float = 10.0):
        self.total, self.start_done, self.enabled, self.every = total, done, enabled, every
        self.t0 = time.monotonic()
        self.last = -math.inf
        self.tty = sys.stderr.isatty()

    def update(self, done: int, failed: int, final: bool = False) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if not (final or self.tty or now - self.last >= self.every):
            return
        self.last = now
        new = done - self.start_done
        rate = new / max(now - self.t0, 1e-9)
        left = (self.total - done) / rate if rate > 0 else math.inf
        line = (f"sweep: {done}/{self.total} trials done ({failed} failed), "
                f"{rate:.2f} trials/s, {left:.0f} s left" if math.isfinite(left) else
                f"sweep: {done}/{self.total} trials done ({failed} failed)")
        end = "\n" if final or not self.tty else ""
        print(("\r" if self.tty else "") + line + " " * 8, end=end, file=sys.stderr, flush=True)


def run(task: str, space, trials: int | None = None, address: str | None = None, *,
        seed: int = 0, grid: int | None = None, fixed: dict | None = None,
        workers: int | None = None, timeout: float | None = None, out: str | Path | None = None,
        resume: bool = False, progress: bool = False, checkpoint_s: float = 30.0,
        ray_init: dict | None = None):
    """Run ``task`` (a name from dexhand.tasks.TASKS) over ``space`` and return the table.

    space: --vary strings, Dimensions, or a dict (see space.as_space).
    trials: random trials (or, with ``grid`` = points per range, the grid's size or None).
    address: a Ray cluster ("auto" or "ray://host:10001"); None starts Ray locally with
        ``workers`` CPUs (default: the machine's). If Ray is already initialised (a
        notebook), that instance is used and left running.
    seed: the sweep's seed; trial i's draws and simulator seed come from (seed, i).
    fixed: task parameters held at a value for every trial (default: the task's).
    timeout: s per trial (None: no limit); a trial over it is killed and recorded
        with status "timeout".
    out: results file (.parquet or .csv); with ``resume``, the trials already in it are
        skipped and the rest appended.
    Returns a pyarrow Table, one row per trial in trial order (``.to_pandas()`` for a
    DataFrame): trial, status ("ok", "error", "timeout"), error, wall_s, command (the
    ``dexhand run`` that reproduces the row), the task's summary keys, param_<name>.
    """
    import ray

    from dexhand.tasks import get_task

    spec = get_task(task)
    dims = as_space(space)
    fixed = dict(fixed or {})
    for name in [d.name for d in dims] + list(fixed):
        spec.param(name)  # a clear error for a parameter the task does not have
    # the task's own names (an alias such as noise.tension becomes tension_noise)
    fixed = {spec.param(k).name: v for k, v in fixed.items()}
    values = [{spec.param(k).name: v for k, v in t.items()}
              for t in make_trials(dims, trials, seed, grid)]
    params_of = [{**spec.defaults(), **fixed, **v} for v in values]
    for p in params_of:
        for prm in spec.params:
            if prm.type is int and p[prm.name] is not None:
                p[prm.name] = int(round(p[prm.name]))
            elif prm.type is bool and not isinstance(p[prm.name], bool):
                # a --vary list's entries are ints, floats or strings: reflex=true,false
                v = str(p[prm.name]).strip().lower()
                if v not in ("true", "false", "1", "0"):
                    raise ValueError(f"--vary {prm.name}: {p[prm.name]!r} is not true or false")
                p[prm.name] = v in ("true", "1")
    header = {"task": task, "space": [d.spec() for d in dims], "trials": len(values),
              "seed": int(seed), "grid": grid, "fixed": fixed}
    journal = None
    if out is not None:
        out = Path(out)
        if out.suffix not in (".parquet", ".csv"):
            raise ValueError(f"results file {out}: the name must end in .parquet or .csv")
        journal = Journal(out.with_name(out.name + ".journal.jsonl"), header, resume)
        if resume and not journal.rows and out.exists():
            for r in read_table(out).to_pylist():
                journal.add(r)
    rows = dict(journal.rows) if journal else {}
    todo = [i for i in range(len(values)) if i not in rows]

    started_ray = False
    if not ray.is_initialized():
        kw = dict(include_dashboard=False, log_to_driver=False, configure_logging=False)
        if address is None:
            # "local": a new instance of our own, never another user's running cluster
            address = "local"
            kw.update(num_cpus=workers or os.cpu_count() or 1,
                      object_store_memory=80 * 1024 * 1024)
        kw.update(ray_init or {})
        ray.init(address=address, **kw)
        started_ray = True
    remote = ray.remote(num_cpus=1, max_retries=0)(_run_trial)
    slots = max(1, int(workers or ray.cluster_resources().get("CPU", 1)))

    def failed_count() -> int:
        return sum(r["status"] != "ok" for r in rows.values())

    bar = Progress(len(values), len(rows), progress)
    running: dict = {}  # ref -> (index, start)
    last_ckpt = time.monotonic()
    try:
        queue = list(todo)
        while queue or running:
            while queue and len(running) < slots:
                i = queue.pop(0)
                running[remote.remote(task, params_of[i])] = (i, time.monotonic())
            ready, _ = ray.wait(list(running), num_returns=1,
                                timeout=1.0 if timeout is not None else 10.0)
            finished = []
            for ref in ready:
                i, _t = running.pop(ref)
                try:
                    finished.append((i, "ok", "", ray.get(ref)))
                except ray.exceptions.TaskCancelledError:
                    finished.append((i, "timeout", f"over the {timeout} s time limit", None))
                except ray.exceptions.RayTaskError as e:
                    cause = e.cause if getattr(e, "cause", None) is not None else e
                    finished.append((i, "error", f"{type(cause).__name__}: {cause}"[:2000], None))
                except ray.exceptions.RayError as e:  # worker crashed, node died, ...
                    finished.append((i, "error", f"{type(e).__name__}: {e}"[:2000], None))
            if timeout is not None:
                now = time.monotonic()
                for ref, (i, t) in list(running.items()):
                    if now - t > timeout:
                        ray.cancel(ref, force=True)
                        running.pop(ref)
                        finished.append((i, "timeout", f"over the {timeout} s time limit", None))
            for i, status, error, summary in finished:
                row = _make_row(i, params_of[i], spec.command(params_of[i]), status, error, summary)
                rows[i] = row
                if journal:
                    journal.add(row)
            bar.update(len(rows), failed_count())
            if out is not None and time.monotonic() - last_ckpt > checkpoint_s:
                write_table(rows_to_table(list(rows.values())), out)
                last_ckpt = time.monotonic()
    finally:
        for ref in running:
            ray.cancel(ref, force=True)
        if journal:
            journal.close()
        if started_ray:
            ray.shutdown()
    bar.update(len(rows), failed_count(), final=True)
    table = rows_to_table(list(rows.values()))
    if out is not None:
        write_table(table, out)
    return table
