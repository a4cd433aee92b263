"""`python -m pcvalve.study`: see `pcvalve.study.cli`."""

import sys

from .cli import main

sys.exit(main())
