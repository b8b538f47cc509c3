"""``python -m virbot_tui``: the ``virbot`` command."""

import sys

from .cli import main

sys.exit(main())
