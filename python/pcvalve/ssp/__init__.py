"""The test rig as an SSP 1.0 system file (System Structure and Parameterization).

- `writer`    a generic writer: components, connectors, connections, units and parameter sets
              as data, checked against the FMUs, written as an `.ssp` archive atomically
- `validate`  the archive against the SSP 1.0 schemas that fmpy ships
- `rig`       the rig as such a system: `target/ssp/PCFlowControlValveRig.ssp`
- `engines`   the file run by fmpy's SSP runner and libcosim's SSP loader, and the fmpy master
              on the same schedule
- `ecco`      the rig under libcosim's ECCO algorithm against fixed steps and the Jacobian
              coupling
- `run`       the command line (`python -m pcvalve.ssp --out target/report/rig`)
"""
