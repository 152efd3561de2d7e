"""Export of a Design: the design file (JSON, loads back), the cut list and the build
sheet (CSV), and the drawing of the body to cut (SVG, and tiled 1:1 on A4 / letter pages
as PDF)."""

from .build_sheet import (
    ANGLE_CONVENTION,
    BUILD_SHEET_COLUMNS,
    build_sheet_rows,
    write_build_sheet,
)
from .cutlist import cutlist_rows, write_cutlist
from .design_file import (
    DESIGN_SCHEMA_VERSION,
    DesignFileError,
    design_from_dict,
    design_to_dict,
    load_design,
    save_design,
)
from .drawing import (
    DrawingError,
    drawing_pdf,
    drawing_svg,
    write_drawing,
    write_drawing_pdf,
)

__all__ = [
    "ANGLE_CONVENTION",
    "BUILD_SHEET_COLUMNS",
    "DESIGN_SCHEMA_VERSION",
    "DesignFileError",
    "DrawingError",
    "build_sheet_rows",
    "cutlist_rows",
    "design_from_dict",
    "design_to_dict",
    "drawing_pdf",
    "drawing_svg",
    "load_design",
    "save_design",
    "write_build_sheet",
    "write_cutlist",
    "write_drawing",
    "write_drawing_pdf",
]
