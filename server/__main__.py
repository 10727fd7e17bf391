"""`python -m server` is the same as the `comptine` console script."""

from server.cli import main

raise SystemExit(main())
