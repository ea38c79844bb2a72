"""The version of crankfe (its own module, so that any module can name it without
importing the package's front door)."""

__version__ = "0.1.0"
