"""The course's studies of its four units, beside the scenarios: what the generic engines run.

The sweep engine (:mod:`orchestrate.sweep`), the SSP engine (:mod:`orchestrate.ssp`) and
the figures (:mod:`orchestrate.plotting`) know no unit of the course; the studies here
fill them in:

- :mod:`.colors`: one colour per signal of the units, for every figure of the course;
- :mod:`.comfort`: the ISO 2631-1 Wk weighting of whole-body vibration;
- :mod:`.ride`: the quarter car on an ISO 8608 random road, analytic RMS values;
- :mod:`.fishing_map` and :mod:`.suspension_design`: the two parameter studies (the
  second adds the ``rms_wk`` reducer to the sweep engine's metrics);
- :mod:`.sweeps`: those studies by name for ``orchestrate sweep``;
- :mod:`.sweep_figures`: the two studies' figures;
- :mod:`.crosscheck`: the exported SSPs run in orchestrate, Ecos, libcosim and fmpy
  (``python -m orchestrate.course.studies.crosscheck``).

Nothing is imported here, so that the colours need no more than the figures do.
"""
