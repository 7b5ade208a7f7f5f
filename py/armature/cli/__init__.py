"""The ``armature`` command line: the parser and ``main`` (:mod:`~armature.cli.app`), and the subcommands, each its arguments beside its work, in a module by concept (:mod:`~armature.cli.command` says what one is).

The top layer: may import every package.
"""
