// How old the data is: the page's clock, the controller's status that is too old to be news, and the page's
// "no data" state, which greys the arm and the numbers.
import { byId } from "./dom.js";
import { fixed } from "./format.js";

const CONTROLLER_STALE_S = 1.0;  // its status comes at 20 Hz or more
const STALE_GREY = "#9ca3af";

// The page's clock in s: performance.now(), as view.frameAt holds it.
export const nowS = () => performance.now() / 1000;

// How old the controller's status c is now.
export function controllerAge(view, c) {
  return c.age_s + (nowS() - view.frameAt);
}

// The controller's status, or null when it is older than a state may be: a dead controller's last word is not news.
export function liveController(view, frame) {
  const c = frame && frame.controller;
  if (!c || !view.hello) return null;
  return controllerAge(view, c) > CONTROLLER_STALE_S ? null : c;
}

// A line's colour: grey while the data is stale.
export function shade(view, colour) {
  return view.stale ? STALE_GREY : colour;
}

// Decides view.stale from the newest state's age, and says so on the page.
export function updateStale(view, canvas) {
  if (!view.hello) return;
  const frame = view.frame;
  const sinceFrame = nowS() - view.frameAt;
  let age = Infinity;
  if (frame && frame.state) age = frame.state.age_s + sinceFrame;
  const stale = !frame || !frame.state || age > view.hello.stale_after_s;
  view.stale = stale;
  document.body.classList.toggle("stale", stale);
  canvas.dataset.stale = String(stale);
  const el = byId("stale");
  el.hidden = !stale;
  if (stale) {
    el.textContent = Number.isFinite(age) ? "no data for " + fixed(age, 1) + " s" : "no data: nothing on " +
      view.hello.channels.state + " yet";
  }
}
