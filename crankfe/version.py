"""The version of crankfe (its own module, so that any module can name it without
importing the package's front door)."""

__version__ = "0.2.0"  # 0.2: result files say their kind and schema (schema 1)
