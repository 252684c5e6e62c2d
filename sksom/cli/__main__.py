"""``python -m sksom.cli``: the same as the ``sksom`` command."""

import sys

from ._main import main

if __name__ == "__main__":  # importing this module (e.g. by name) runs nothing
    sys.exit(main())
