"""The package version (``pyproject.toml``'s), in a module of its own: the layers that record it (a dataset's
manifest, a result's provenance) read it here, not from the package ``__init__``, which imports every domain's
registration and so sits above them all."""

__version__ = "0.1.0"
