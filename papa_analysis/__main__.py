"""``python -m papa_analysis`` is the ``papa`` command."""

from papa_analysis.cli import main

raise SystemExit(main())
