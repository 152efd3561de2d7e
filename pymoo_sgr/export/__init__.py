"""Export of a Design: the design file (JSON, loads back) and the cut list (CSV)."""

from .cutlist import cutlist_rows, write_cutlist
from .design_file import (
    DESIGN_SCHEMA_VERSION,
    DesignFileError,
    design_from_dict,
    design_to_dict,
    load_design,
    save_design,
)

__all__ = [
    "DESIGN_SCHEMA_VERSION",
    "DesignFileError",
    "cutlist_rows",
    "design_from_dict",
    "design_to_dict",
    "load_design",
    "save_design",
    "write_cutlist",
]
