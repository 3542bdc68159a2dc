"""`python -m hindsight ...`: the same command line as the `hindsight` console script."""

from hindsight.cli import main

raise SystemExit(main())
