"""The package's version (one place: ``fowtfd.__version__`` and every file's provenance)."""

__version__ = "0.1.0"
