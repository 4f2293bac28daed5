"""exactstreet: exact verification of walking-in-streets strategies (see README.md)."""

#: The package version (the single source: ``pyproject.toml`` reads it from here).
__version__ = "0.1.0"
