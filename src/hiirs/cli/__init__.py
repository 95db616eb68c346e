"""Command-line interface: ``hiirs <command> [options]``."""
