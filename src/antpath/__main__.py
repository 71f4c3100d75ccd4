"""``python -m antpath``: the same command as the ``antpath`` console script."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
