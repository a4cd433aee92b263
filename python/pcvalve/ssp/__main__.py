"""`python -m pcvalve.ssp`: the rig's SSP file and its runs (`run.main`)."""

import sys

from .run import main

sys.exit(main())
