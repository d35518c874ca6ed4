"""lite6: command line, shell and simulator for the UFACTORY Lite 6 arm."""

__version__ = "0.1.0"
