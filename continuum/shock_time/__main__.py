"""``python -m continuum.shock_time``: see :func:`continuum.shock_time.cli.main`."""

from .cli import main

raise SystemExit(main())
