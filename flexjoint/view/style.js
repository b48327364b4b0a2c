// Twin of flexjoint/view/style.py: the Okabe-Ito palette, each quantity's colour, the
// dashed reference style and the damping regimes' line styles (a Python tuple such as
// (0, (5, 3)) is the array [0, [5, 3]] here).

/** The eight Okabe-Ito colours, by name. */
export const OKABE_ITO = {
  black: "#000000", orange: "#E69F00", sky_blue: "#56B4E9", bluish_green: "#009E73",
  yellow: "#F0E442", blue: "#0072B2", vermillion: "#D55E00", reddish_purple: "#CC79A7",
};

/** Colour for each quantity drawn in the course. */
export const COLORS = {
  motor: OKABE_ITO.blue, load: OKABE_ITO.orange, twist: OKABE_ITO.bluish_green,
  reference: OKABE_ITO.vermillion, mean: OKABE_ITO.black, cursor: OKABE_ITO.black,
  kinetic: OKABE_ITO.sky_blue, spring: OKABE_ITO.bluish_green, stored: OKABE_ITO.blue,
  loss: OKABE_ITO.vermillion, motor_work: OKABE_ITO.reddish_purple, load_work: OKABE_ITO.orange,
  undamped: OKABE_ITO.blue, underdamped: OKABE_ITO.bluish_green, critical: OKABE_ITO.vermillion,
  overdamped: OKABE_ITO.reddish_purple,
};

/** Line style of reference curves: matplotlib's (offset, (on, off)). */
export const DASHED = [0, [5, 3]];

/** Line style of each damping regime. */
export const REGIME_LINESTYLES = {
  undamped: [0, [1, 1.5]], underdamped: "-", critical: [0, [7, 2.5]],
  overdamped: [0, [7, 2, 1.5, 2]],
};

/**
 * The hex colour drawn for `name`: a key of COLORS, of OKABE_ITO, or a hex colour.
 * @param {string} name
 * @returns {string} "#RRGGBB"
 */
export function hexColor(name) {
  if (Object.hasOwn(COLORS, name)) return COLORS[name];
  if (Object.hasOwn(OKABE_ITO, name)) return OKABE_ITO[name];
  if (typeof name === "string" && name.startsWith("#")) return name;
  throw new Error(`color must be a key of flexjoint.view.style.COLORS or OKABE_ITO or a hex colour, got ${name}`);
}
