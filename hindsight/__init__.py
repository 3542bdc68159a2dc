"""Hindsight's command line: the one package that imports the compiler, the backends and the runtime."""

__version__ = "0.2.0"
