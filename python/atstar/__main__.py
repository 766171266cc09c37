"""``python -m atstar``: the same as the ``atstar`` command."""

import sys

from .cli import main

sys.exit(main())
