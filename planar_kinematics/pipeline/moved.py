"""Old module paths kept working: each warns once and is the module it moved to."""

import importlib
import sys
import warnings


def moved(old, new):
    """Make module ``old`` the module ``new``, with a DeprecationWarning naming ``new``."""
    warnings.warn(f'{old} moved to {new}; import it from there', DeprecationWarning,
                  stacklevel=3)
    sys.modules[old] = importlib.import_module(new)
