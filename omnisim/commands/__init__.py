"""One module per ``omnisim`` sub-command, each with ``add_arguments(parser)`` and ``run(args) -> int``."""
