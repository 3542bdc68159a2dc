"""Hindsight's command line: the one package that imports the compiler, the backends and the runtime."""

__version__ = "0.1.0"
