"""Bring recorded logs into the dataset format.

- :func:`import_wide` with a TOML mapping (:func:`read_mapping`): wide per-frame logs such
  as Unity or tracker CSVs (``wide``, ``mapping``); ``docs/importing.md`` describes the
  mapping file.
- :func:`export_bids`, :func:`import_bids`, :func:`read_bids_frames`: BIDS 1.9 motion
  (``bids``).
"""

from papa_analysis.importers.bids import export_bids, import_bids, read_bids_frames
from papa_analysis.importers.mapping import Mapping, Transform, read_mapping
from papa_analysis.importers.wide import import_wide

__all__ = [
    "Mapping",
    "Transform",
    "export_bids",
    "import_bids",
    "import_wide",
    "read_bids_frames",
    "read_mapping",
]
