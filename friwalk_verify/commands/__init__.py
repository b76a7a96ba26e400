"""One module per CLI subcommand: ``HELP``, ``add_arguments(parser)``, ``run(args) -> int``.

Layer 10, the front (with :mod:`friwalk_verify.cli`). May import: everything; heavy
modules only inside ``run``, so that ``import friwalk_verify.cli`` stays cheap.
"""

#: The subcommands are modules of this package, listed in :data:`friwalk_verify.cli.COMMANDS`.
__all__: list[str] = []
