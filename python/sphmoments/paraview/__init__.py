"""The ParaView plugin of sphmoments: the "SPH Moments" and "SPH Classify" filters.

ParaView loads the plugin file itself (see docs/paraview.md); importing this package does not
import ParaView. ``plugin_path()`` is the file to load in ParaView (Tools > Manage Plugins >
Load New, or ``LoadPlugin(plugin_path(), ns=globals())`` in pvpython), ``plugin_dir()`` the
directory to put on ``PV_PLUGIN_PATH``. The plugin file imports its parts from the subpackage
``sphmoments.paraview.plugin`` (a directory of its own, which ParaView does not load as plugins).
"""

import os

__all__ = ["plugin_dir", "plugin_path"]


def plugin_dir() -> str:
    """The directory holding the plugin file (for ``PV_PLUGIN_PATH``)."""
    return os.path.dirname(os.path.abspath(__file__))


def plugin_path() -> str:
    """The plugin file, ``sphmoments_filters.py``."""
    return os.path.join(plugin_dir(), "sphmoments_filters.py")
