"""The package version, defined once: ``pyproject.toml`` reads it (``[tool.hatch.version]``), the package
exports it as ``minibehavior_abil.__version__``, and the layers that stamp it into datasets and rows import it
from here (importing the package's ``__init__``, which names the whole public API, would be an upward import)."""

__version__ = "0.1.0"
