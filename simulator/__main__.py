"""``python -m simulator`` is the ``bogie`` command."""

import sys

from simulator.cli import console_main

sys.exit(console_main())
