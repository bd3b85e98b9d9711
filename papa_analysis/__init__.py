"""papa-analysis: reproduce the PAPA pick-and-place study on recorded or simulated data.

The subpackages follow one direction of dependency (see the README):
``geometry`` and ``schema`` describe the task and the data; ``io`` loads, validates and
saves datasets; ``model`` and ``simulate`` produce simulated studies; the analyses
(``events``, ``decisions``, ``fit``, ``kinematics``, ``clustering``, ``heatmaps``,
``stats``) take and return pandas tables; ``report`` and ``cli`` sit on top.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("papa-analysis")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0+unknown"

__all__ = ["__version__"]
