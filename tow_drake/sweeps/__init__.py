"""Parameter sweeps: many scenarios, one table, on a Dask cluster.

A sweep is a base :class:`~tow_drake.scenarios.Scenario` and a design that changes some of
its fields case by case: a full-factorial ``grid`` or a seeded ``random`` design. Any
scenario field can be swept, nested ones by a dotted path (``cable.length``,
``water.current``, ``towfish.mass``) and list entries by their index
(``water.current.0``, the current's north component). Each case is the base scenario with
its overrides applied through the dataclasses' constructors (:func:`apply_overrides`), so
the schema validates every value; a case the schema refuses is recorded as failed with
the schema's message, like one whose run stops.

The sweep file (YAML)::

    name: speed_length             # optional; default the file's stem
    scenario: ../scenarios/x.yaml  # optional base scenario, relative to this file
                                   # (default: Scenario()); `base: x.yaml` also works
    base:                          # optional overrides of the base (dotted or nested)
      duration: 20.0
      heading: {times: [0.0], values: [0.0]}
    grid:                          # either a full factorial ...
      tow_speed: [1.5, 2.0, 3.0]
      cable.length: [100.0, 500.0]
    random:                        # ... or a seeded random design
      seed: 1
      count: 200
      fields:
        cable.length: {low: 50.0, high: 1000.0}
        num_elements: {low: 10, high: 80}      # an integer field draws integers
        towing_controller: {choices: [autopilot, pd, nn]}
    figures: [steady_tow.towed_body_depth_m, peak_towing_end_force_n]   # optional

:func:`run_sweep` runs the cases on a Dask ``distributed`` cluster (a
:class:`~distributed.LocalCluster` of one single-threaded process per worker, or an
existing cluster by its scheduler's address) and writes, into its output folder:

- ``results.csv`` and ``results.json``: one row a case: the case's index and id, a run
  id, ``status`` (``ok`` or ``failed``), where it failed (``failed_at``: ``scenario``,
  the schema refused a value; ``run``, the statics or the simulation stopped; ``worker``,
  the worker process died), the error's type and message, its wall time, whether any
  logged value of a completed run is NaN or infinite (``nan_in_logs``), the inputs (the
  overrides, flattened: ``water.current.0``) and the run's key figures
  (:attr:`~tow_drake.scenarios.run.TowRun.summary` flattened:
  ``steady_tow.towed_body_depth_m``). Both files are rewritten atomically (a temporary
  file renamed) each time a case finishes;
- ``figures/*.png``: each key figure against each numeric swept field.

A sweep resumes: a case whose id (a hash of its overrides) is already in the table is
not run again, so an interrupted sweep started again runs only what is missing, and a
random design whose ``count`` grows keeps its first cases (they are drawn in order). A
failed case is finished too (its failure is its result). The folder remembers a hash of
the base scenario and refuses to resume a sweep on another base.

With ``scheduler``, the workers of that cluster must import the same ``tow_drake``.
"""

from tow_drake.sweeps.figures import plot_figures
from tow_drake.sweeps.overrides import apply_overrides, resolve_path
from tow_drake.sweeps.results import (
    FIGURES,
    META_COLUMNS,
    RESULTS_CSV,
    RESULTS_JSON,
    STATUS_FAILED,
    STATUS_OK,
    flatten,
    load_results,
    logs_have_nan,
    read_results,
    table_row,
    write_table,
)
from tow_drake.sweeps.run import run_case, run_sweep
from tow_drake.sweeps.spec import (
    DEFAULT_FIGURES,
    RandomDesign,
    RandomField,
    SweepCase,
    SweepSpec,
    case_id,
)

__all__ = [
    "DEFAULT_FIGURES",
    "FIGURES",
    "META_COLUMNS",
    "RESULTS_CSV",
    "RESULTS_JSON",
    "STATUS_FAILED",
    "STATUS_OK",
    "RandomDesign",
    "RandomField",
    "SweepCase",
    "SweepSpec",
    "apply_overrides",
    "case_id",
    "flatten",
    "load_results",
    "logs_have_nan",
    "plot_figures",
    "read_results",
    "resolve_path",
    "run_case",
    "run_sweep",
    "table_row",
    "write_table",
]
