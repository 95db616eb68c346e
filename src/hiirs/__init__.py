"""hiirs: frequency-domain models of hydraulically interconnected regenerative suspensions."""

from hiirs.errors import ConfigError, HiirsError, ModelError, NetworkError

__version__ = "0.1.0"

__all__ = ["ConfigError", "HiirsError", "ModelError", "NetworkError", "__version__"]
