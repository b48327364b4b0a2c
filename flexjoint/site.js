// The static site's script (flexjoint/site.py writes it beside every lesson page): mount
// every panel live with the course bundle, then hide each mounted panel's static copy.
//
// A panel's box (.fj-site-panel) holds its mount point (.fj-mount, the JSON state of its
// live view) and its static copy (.fj-site-static: the PNG with its alt text and the
// readouts), which shows until this script says otherwise: without JavaScript, or where
// the bundle cannot load (a page opened from disk: browsers load no module from file://),
// the reader still gets the starting state. A panel whose browser view the bundle lacks
// draws nothing; its box says so and keeps its static copy.
//
// Each box ends with data-fj-live = "true" (live, static copy hidden) or "missing";
// <html data-fj-mounted="N"> counts the live ones once this script has run.

import { mountAll } from "./flexjoint.js";

function settle() {
  let error = null;
  try {
    mountAll(document);
  } catch (err) {   // one panel that cannot be laid out must not leave the others unmounted
    error = err;
  }
  let live = 0;
  for (const box of document.querySelectorAll(".fj-site-panel")) {
    const mount = box.querySelector(":scope > .fj-mount");
    if (!mount) continue;     // left static by the builder (its message is already shown)
    const view = mount.querySelector(":scope > .fj-live");
    if (view && Number(view.dataset.frame || 0) >= 1) {
      box.dataset.fjLive = "true";
      live += 1;
    } else {
      box.dataset.fjLive = "missing";
      mount.hidden = true;
      const message = box.querySelector(".fj-site-message");
      if (message) message.hidden = false;
    }
  }
  document.documentElement.dataset.fjMounted = String(live);
  if (error) throw error;
}

settle();
