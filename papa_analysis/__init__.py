"""papa-analysis: reproduce the PAPA pick-and-place study on recorded or simulated data.

The subpackages follow one direction of dependency (see the README):
``geometry`` and ``schema`` describe the task and the data; ``io`` loads, validates and
saves datasets; ``model`` and ``simulate`` produce simulated studies; the analyses
(``events``, ``decisions``, ``fit``, ``kinematics``, ``clustering``, ``heatmaps``,
``stats``) take and return pandas tables; ``report`` and ``cli`` sit on top.
"""

#: The single source of the version: pyproject.toml reads it from here, and importing it
#: costs nothing (``importlib.metadata`` would add a tenth of a second to every command).
__version__ = "0.1.0"

__all__ = ["__version__"]
