"""``python -m thickflow_events``: the ``thickflow`` command line.

>>> from thickflow_events.__main__ import main
>>> main.__module__, main(["run", "--periods", "1", "--format", "csv"])
n,kind,time,x,emitted,front_speed
1,front_A_to_B,26/3,-13/5,23/52,-3/23
2,uphill_at_wall,169/15,0,90/169,-3/23
('thickflow_events.cli', 0)
"""

from __future__ import annotations

import sys

from .cli import main

__all__ = ["main"]

if __name__ == "__main__":
    sys.exit(main())
