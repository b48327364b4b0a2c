"""Colours and line styles shared by every figure and chart of the course.

The palette is Okabe and Ito's colour-blind-safe set. Each physical quantity
keeps one colour everywhere (motor blue, load orange, twist bluish green,
mean angle black, references dashed vermillion), so a student recognises a
curve across lessons; no quantity shares its colour with another drawn in the
same figure.
"""

from __future__ import annotations

__all__ = ["OKABE_ITO", "COLORS", "DASHED", "REGIME_LINESTYLES", "hex_color"]

#: The eight Okabe-Ito colours, by name.
OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky_blue": "#56B4E9",
    "bluish_green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish_purple": "#CC79A7",
}

#: Colour for each quantity drawn in the course.
COLORS = {
    "motor": OKABE_ITO["blue"],
    "load": OKABE_ITO["orange"],
    "twist": OKABE_ITO["bluish_green"],
    "reference": OKABE_ITO["vermillion"],
    "mean": OKABE_ITO["black"],
    "cursor": OKABE_ITO["black"],
    "kinetic": OKABE_ITO["sky_blue"],
    "spring": OKABE_ITO["bluish_green"],
    "stored": OKABE_ITO["blue"],
    "loss": OKABE_ITO["vermillion"],
    "motor_work": OKABE_ITO["reddish_purple"],
    "load_work": OKABE_ITO["orange"],
    "undamped": OKABE_ITO["blue"],
    "underdamped": OKABE_ITO["bluish_green"],
    "critical": OKABE_ITO["vermillion"],
    "overdamped": OKABE_ITO["reddish_purple"],
}

#: Line style for reference (equilibrium, exact) curves.
DASHED = (0, (5, 3))

#: Line style of each damping regime, so the four regimes differ without colour.
REGIME_LINESTYLES = {
    "undamped": (0, (1, 1.5)),
    "underdamped": "-",
    "critical": (0, (7, 2.5)),
    "overdamped": (0, (7, 2, 1.5, 2)),
}


def hex_color(name: str) -> str:
    """The hex colour a figure or live chart draws for `name`.

    Parameters
    ----------
    name : str
        A key of :data:`COLORS` (a quantity, e.g. ``"twist"``), a key of
        :data:`OKABE_ITO` (``"vermillion"``), or a hex colour (``"#0072B2"``).

    Returns
    -------
    str
        ``"#RRGGBB"``.

    Raises
    ------
    ValueError
        Any other name.
    """
    if name in COLORS:
        return COLORS[name]
    if name in OKABE_ITO:
        return OKABE_ITO[name]
    if isinstance(name, str) and name.startswith("#"):
        return name
    raise ValueError(f"color must be a key of flexjoint.view.style.COLORS or OKABE_ITO "
                     f"or a hex colour, got {name!r}")
