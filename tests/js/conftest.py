"""The browser twins' tests (``flexjoint/**/*.js`` run in Node): puts ``jsrun.py`` on the path.

The helpers are in ``jsrun.py`` beside this file (one Node process per test module, fed a
JSON batch). Without ``node`` the tests skip, unless ``FLEXJOINT_REQUIRE_NODE=1`` makes that
a failure.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
