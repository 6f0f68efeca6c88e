"""``dexhand sweep``: a task of ``dexhand run`` over many randomized (or gridded) trials on
Ray, local by default or on a cluster, with a results table, success rates and maps.

    import dexhand.sweep as sweep
    table = sweep.run("hold", ["pull_force=0:5", "friction=0.2:1.0"], trials=200,
                      out="out/hold.parquet")
    print("\\n".join(sweep.summary_lines(sweep.summarize(table))))
    sweep.plot_map(table, "out/hold_map.png")

Ray and pyarrow are the optional extra ``dexhand[sweep]``; a task plugs in by calling
dexhand.tasks.register_task (dexhand/tasks/registry.py).
"""

from .analysis import boundary, plot_map, summarize, summary_lines, wilson_interval
from .runner import read_table, rows_to_table, run
from .space import Dimension, as_space, make_trials, parse_vary, trial_seed

__all__ = ["Dimension", "as_space", "boundary", "make_trials", "parse_vary", "plot_map",
           "read_table", "rows_to_table", "run", "summarize", "summary_lines", "trial_seed",
           "wilson_interval"]
