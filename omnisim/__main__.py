"""``python -m omnisim``: the command line (see :mod:`omnisim.cli`)."""

import sys

try:
    from omnisim.cli import main
except KeyboardInterrupt:  # Ctrl-C while Python imports the command line, before its own handling is set up
    words = [a for a in sys.argv[1:2] if not a.startswith("-")]
    sys.stderr.write(" ".join(["omnisim", *words]) + ": interrupted\n")
    sys.exit(130)

sys.exit(main())
