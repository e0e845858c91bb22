"""``python -m springgrasp.cli``."""
from . import main

raise SystemExit(main())
