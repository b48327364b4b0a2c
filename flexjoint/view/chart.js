// Twin of flexjoint/view/chart.py's declarations: a Curve and a Plot hold the same fields,
// with the same defaults, as the Python named tuples (a view made in either language
// describes the same chart). Data are numbers or Float64Arrays, in the units of the
// plot's axis labels.

/**
 * One line (or marker) of a Plot.
 * @param {string} key unique within a chart
 * @param {string} label legend text
 * @param {number|Float64Array} x
 * @param {number|Float64Array} y broadcast against x (a number: a horizontal line)
 * @param {string} [color="motor"] a key of style COLORS or OKABE_ITO, or a hex colour
 * @param {{dashed?: boolean, marker?: string|null, linestyle?: (string|Array)|null}} [style]
 * @returns {object} {key, label, x, y, color, dashed, marker, linestyle}
 */
export function Curve(key, label, x, y, color = "motor", { dashed = false, marker = null, linestyle = null } = {}) {
  return { key, label, x, y, color, dashed, marker, linestyle };
}

/**
 * One axes of a chart.
 * @param {Array<object>} curves Curves
 * @param {string} xlabel with its unit, e.g. "Time (s)"
 * @param {string} ylabel with its unit
 * @param {{xscale?: string, yscale?: string, cursor?: number|null, ylim?: number[]|null,
 *          cursor_label?: string|null}} [options] scales "linear" or "log"
 * @returns {object} {curves, xlabel, ylabel, xscale, yscale, cursor, ylim, cursor_label}
 */
export function Plot(curves, xlabel, ylabel, { xscale = "linear", yscale = "linear", cursor = null, ylim = null, cursor_label = null } = {}) {
  return { curves, xlabel, ylabel, xscale, yscale, cursor, ylim, cursor_label };
}
