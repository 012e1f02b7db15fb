"""``python -m omnisim``: the command line (see :mod:`omnisim.cli`)."""

import sys

from omnisim.cli import main

sys.exit(main())
