// The course's browser bundle, beside flexjoint/lessons/browser.py (which builds it): the
// live view and every lesson's browser view, registered under its module's name, so a
// panel whose spec says {"view": "modal"} is computed by lessons/modal.js's panelView.

import { mount as liveMount, mountAll as liveMountAll, register, render as liveRender } from "../view/live.js";
import { panelView as control } from "./control.js";
import { panelView as coupling } from "./coupling.js";
import { panelView as damping } from "./damping.js";
import { panelView as encoder } from "./encoder.js";
import { panelView as energy } from "./energy.js";
import { panelView as feedforward } from "./feedforward.js";
import { panelView as lab } from "./lab.js";
import { panelView as modal } from "./modal.js";
import { panelView as numerical } from "./numerical.js";
import { panelView as ringdown } from "./ringdown.js";
import { panelView as shaping } from "./shaping.js";
import { panelView as start } from "./start.js";
import { panelView as twist } from "./twist.js";

register("control", control);
register("coupling", coupling);
register("damping", damping);
register("encoder", encoder);
register("energy", energy);
register("feedforward", feedforward);
register("lab", lab);
register("modal", modal);
register("numerical", numerical);
register("ringdown", ringdown);
register("shaping", shaping);
register("start", start);
register("twist", twist);


/** anywidget's entry (view/live.js render). */
export const render = liveRender;
/** A live view with no kernel behind it (view/live.js mount). */
export const mount = liveMount;
/** Every .fj-mount of a page (view/live.js mountAll). */
export const mountAll = liveMountAll;
