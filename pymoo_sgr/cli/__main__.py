"""``python -m pymoo_sgr.cli`` = ``pymoo-sgr``."""

import sys

from pymoo_sgr.cli import main

sys.exit(main())
