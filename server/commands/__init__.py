"""Implementations of the `comptine` subcommands, imported only when chosen."""
