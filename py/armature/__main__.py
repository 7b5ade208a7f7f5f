"""``python -m armature``: the command line.

Ctrl-C before the command line's own handler is in place (while the kit is
still being imported) is one line too, not a traceback: nothing was written yet.
"""

import sys

try:
    from armature.cli.app import main

    code = main()
except KeyboardInterrupt:
    print("armature: stopped by signal 2; exports left as they were", file=sys.stderr)
    code = 130
sys.exit(code)
