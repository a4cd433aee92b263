"""The test-rig report: the bypass sweep of the paper's experiment (Section 4.1, Fig. 7), the
coupling study and the libcosim comparison, written to ``--out`` (figures, ``report.md``,
``summary.json``, ``coupling.csv``).

    .venv/bin/python rig/run.py --out target/report/rig

The FMUs are the packed ones in ``target/fmu`` (``cargo run --release -p fmu-pack``), or in
``RIG_FMU_DIR``. ``--quick`` skips the sweep's step study and runs the coupling study at four
steps only.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

# Run as a script (`python rig/run.py`): the `rig` package is the parent of this directory.
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rig import report  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("target/report/rig"), help="output directory")
    parser.add_argument("--quick", action="store_true", help="a shorter study (for a smoke test)")
    args = parser.parse_args(argv)
    summary = report.write(args.out, quick=args.quick)
    t = summary["timings_s"]
    print(f"rig report written to {args.out}/ (report.md, summary.json, coupling.csv, *.png) in {t['total']:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
