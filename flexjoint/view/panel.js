// Twin of flexjoint/view/panel.py's View and readout_html: what a panel shows for one set
// of slider values, and its readouts as the same HTML table, character for character.

/**
 * What a panel shows for one set of slider values.
 * @param {Array<object>} plots Plots (chart.js), the same curve keys for every value
 * @param {string} description one line
 * @param {Array<[string, string]>} readouts (label with unit, formatted value)
 * @param {string} [note=""] a sentence under the readouts
 * @param {{readouts_html?: string, status_html?: string}} [html] the readouts' own HTML
 *   (instead of readoutHtml's table) and a status line's (the lab's)
 * @returns {object} {plots, description, readouts, note, readouts_html, status_html}
 */
export function View(plots, description, readouts, note = "", { readouts_html = "", status_html = "" } = {}) {
  return { plots, description, readouts, note, readouts_html, status_html };
}

/**
 * Python's html.escape(text): & < > " and ' as entities.
 * @param {string} text
 * @returns {string}
 */
export function escapeHtml(text) {
  return String(text).replaceAll("&", "&amp;").replaceAll("<", "&lt;").replaceAll(">", "&gt;")
    .replaceAll('"', "&quot;").replaceAll("'", "&#x27;");
}

/**
 * The readouts of `view` as the HTML table panel.py's readout_html writes (or the view's own).
 * @param {object} view a View
 * @returns {string}
 */
export function readoutHtml(view) {
  if (view.readouts_html) return view.readouts_html;
  const rows = view.readouts.map(([label, value]) =>
    `<tr aria-atomic="true"><th scope="row">${escapeHtml(label)}</th><td>${escapeHtml(value)}</td></tr>`).join("");
  const note = view.note ? `<p class="fj-readout-note">${escapeHtml(view.note)}</p>` : "";
  return `<table class="fj-readout-table">${rows}</table>${note}`;
}
