// The targets this page sends, and what became of them: sent, refused, moving, reached, rejected, or not
// answered, in the line under the form.
import { byId } from "./dom.js";
import { fixed } from "./format.js";
import { sendRequest } from "./socket.js";
import { liveController } from "./stale.js";

export function showResult(text, error) {
  const el = byId("request-result");
  el.textContent = text;
  el.className = error ? "error" : "";
}

// Sends request; text says what it asks for, in the operator's words. view.sent follows it by the id the view
// gives it.
export function sendTarget(view, request, text) {
  if (!sendRequest(view, request)) {
    showResult("not sent: the view is not reachable", true);
    return;
  }
  view.sent = { id: 0, kind: request.type, text };
  showResult("sending " + text + " …", false);
}

export function onReply(view, reply) {
  if (!reply.ok) {
    showResult("refused: " + reply.message, true);
    if (view.sent) view.sent.id = -1;
    return;
  }
  if (view.sent) view.sent.id = reply.id;
  showResult("sent target " + reply.id + ": " + reply.message.replace(/^sent /, ""), false);
}

// What became of the target this page sent.
export function followSent(view, frame) {
  const sent = view.sent;
  const c = liveController(view, frame);
  if (!sent || sent.id <= 0 || !c) return;
  if (c.last_rejected_utime === sent.id) {
    showResult("rejected: " + c.last_rejection, true);
  } else if (c.target_utime === sent.id) {
    if (c.mode === "holding") showResult("reached " + sent.text, false);
    else if (c.mode === "moving") showResult("moving to " + sent.text + ": " + fixed(c.progress * 100, 0) + " %", false);
    else if (c.mode === "fault") showResult("fault: " + c.message, true);
  } else if (frame.sent_target && frame.sent_target.id === sent.id && frame.sent_target.given_up) {
    showResult("the controller did not answer target " + sent.id + ": is arm-controller running?", true);
  }
}
