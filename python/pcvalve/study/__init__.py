"""Design studies of the valve FMU at scale: tolerance Monte Carlo, design maps, temperature.

`python -m pcvalve.study STUDY.toml --out DIR` (`make study`): the study file (`spec`) sets
which parameters vary and how, and which evaluations and figures of merit (`evaluate`, on the
report's scenarios) each sample gets; `engine` runs the samples in batches, serially or on Dask
distributed, into the Parquet dataset `DIR/results/`, resumable; `report` writes the plots and
`DIR/report.md`; `bench` measures the samples per second of each way to run.
"""
