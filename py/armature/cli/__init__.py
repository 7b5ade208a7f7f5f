"""The ``armature`` command line: the parser and ``main`` (:mod:`~armature.cli.app`), one short function per subcommand (:mod:`~armature.cli.commands`).

The top layer: may import every package.
"""
