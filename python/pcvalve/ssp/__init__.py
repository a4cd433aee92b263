"""The test rig as an SSP 1.0 system file (System Structure and Parameterization).

- `writer`    a generic writer: components, connectors, connections, units and parameter sets
              as data, checked against the FMUs, written as an `.ssp` archive atomically
- `validate`  the archive against the SSP 1.0 schemas that fmpy ships
"""
