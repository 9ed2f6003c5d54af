"""Design studies (docs/design-studies.md): a machine's dimensions swept over a sample of
designs, each design's workspace (or trajectory) run through both models, one row of global
indices, mass and FE - analytic discrepancy per design, on Dask.

- :mod:`.keypaths`: reading and setting a case's numeric keys by key path.
- :mod:`.constraints`: the safe inequalities between parameters, and on results.
- :mod:`.sampling`: grid, Latin hypercube and Sobol' samples, seeded.
- :mod:`.spec`: the ``study: design`` case file.
- :mod:`.mass`: the moving mass of a design.
- :mod:`.evaluate`: one design -> one row (pure: the same values give the same row anywhere).
- :mod:`.journal`: the results file, appended as designs finish and read back on a restart.
- :mod:`.execute`: the designs on a Dask cluster (local by default), chunked and retried.
- :mod:`.summary`, :mod:`.plots`: best designs, Pareto front, sensitivities, figures.
- :mod:`.sobol`: the Saltelli design and its Sobol' indices (``sampling: {method: saltelli}``).
- :mod:`.datafiles`, :mod:`.parquet`, :mod:`.netcdf`: the finished study as Parquet and the best
  design's maps as NetCDF (the optional extra ``data``).
"""
