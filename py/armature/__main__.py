"""``python -m armature``: the command line."""

import sys

from armature.cli import main

sys.exit(main())
