"""``python -m armature``: the command line."""

import sys

from armature.cli.app import main

sys.exit(main())
