// The page's text: the arm's name and what the page may do (from the greeting), and from each frame the joints,
// the tool pose, the controller, the plant and the bridge. Each number is also in its cell's data-value.
import { byId, setBadge } from "./dom.js";
import { deg, fixed } from "./format.js";
import { controllerAge, liveController } from "./stale.js";

export function showHello(hello, canvas) {
  byId("arm-name").textContent = hello.channel_prefix ? "arm " + hello.channel_prefix : "channels " + hello.channels.state;
  for (const el of document.querySelectorAll(".chart-span")) el.textContent = String(hello.chart_s);
  const controls = document.querySelectorAll("#pose-form input, #pose-form select, #joint-form input, #joint-form button");
  for (const el of controls) el.disabled = !hello.control;
  byId("control-note").textContent = hello.control
    ? "A click in the workspace sends a pose target there, with this α and elbow."
    : "This view only watches: start arm-view with --control to send targets.";
  byId("control-note").className = hello.control ? "hint" : "error";
  byId("workspace-hint").textContent = hello.control ? "click to send the tool there" : "watching only";
  canvas.dataset.control = String(hello.control);
}

function cell(id, valueRad, text) {
  const el = byId(id);
  el.textContent = text;
  if (valueRad === undefined) delete el.dataset.value;
  else el.dataset.value = String(valueRad);
}

function showJoints(s, c) {
  for (let i = 0; i < 3; i++) {
    const n = i + 1;
    if (s) {
      cell("q" + n, s.q[i], fixed(deg(s.q[i]), 2) + "°");
      cell("w" + n, s.w[i], fixed(deg(s.w[i]), 1) + "°/s");
      cell("tau" + n, s.tau[i], fixed(s.tau[i], 3) + " N·m");
    }
    if (c) cell("qref" + n, c.q_ref[i], fixed(deg(c.q_ref[i]), 2) + "°");
    if (c && c.external_torque.length === 3) {
      cell("ext" + n, c.external_torque[i], fixed(c.external_torque[i], 3) + " N·m");
      byId("ext" + n).classList.toggle("contact", c.contact);
    }
  }
  byId("tool-pose").textContent = s
    ? "tool x " + fixed(s.tool[0], 4) + " m, y " + fixed(s.tool[1], 4) + " m, α " + fixed(deg(s.tool[2]), 2) + "°"
    : "no ARM_STATE yet";
}

function targetLine(c) {
  let line = "no target";
  if (c.target_type === "pose") {
    line = "target x " + fixed(c.target_pose[0], 4) + " m, y " + fixed(c.target_pose[1], 4) + " m, α " +
      fixed(deg(c.target_pose[2]), 2) + "°, elbow " + c.target_elbow;
  } else if (c.target_type === "joint") {
    line = "target joints " + c.target_q.map((q) => fixed(deg(q), 2) + "°").join(", ");
  } else if (c.target_type === "program") {
    line = "program " + (c.program_name ? "“" + c.program_name + "” " : "") + "move " + c.program_move + " of " +
      c.program_moves + ": to x " + fixed(c.target_pose[0], 4) + " m, y " + fixed(c.target_pose[1], 4) + " m";
  } else if (c.target_type === "excitation") {
    line = "excitation " + (c.program_name ? "“" + c.program_name + "” " : "") + "from joints " +
      c.target_q.map((q) => fixed(deg(q), 2) + "°").join(", ");
  }
  if (c.target_type !== "none") line += "; progress " + fixed(c.progress * 100, 0) + " %";
  return line;
}

function showController(view, frame) {
  const c = frame.controller;
  if (c && !liveController(view, frame)) {
    setBadge(byId("mode"), "no controller status for " + fixed(controllerAge(view, c), 0) + " s", "bad");
  } else if (c) {
    const kinds = { holding: "ok", moving: "ok", idle: "", rejected: "bad", fault: "bad" };
    setBadge(byId("mode"), c.mode, kinds[c.mode] ?? "warn");
    byId("controller-message").textContent = c.message || "";
    byId("target-line").textContent = targetLine(c);
    // The operator's layer: the override, the rate the path plays at now, and a stop or pause under way.
    let motion = "speed override " + fixed(c.speed_override * 100, 0) + " %";
    if (Math.abs(c.speed_rate - c.speed_override) > 1e-6) motion += " (now " + fixed(c.speed_rate * 100, 0) + " %)";
    if (c.motion_state && c.motion_state !== "running") motion += "; " + c.motion_state;
    byId("motion-line").textContent = motion;
    byId("motion-line").dataset.state = c.motion_state || "running";
    byId("motion-line").dataset.override = String(c.speed_override);
    byId("rejection").textContent = c.last_rejected_utime ? "last rejected target: " + c.last_rejection : "";
    showReflex(c.reflex);
  }
}

// A latched reflex, in red: what tripped, on which joint, its value against its threshold, and the reaction.
function showReflex(r) {
  const el = byId("reflex");
  el.hidden = !r;
  if (!r) {
    el.textContent = "";
    delete el.dataset.reflex;
    return;
  }
  const unit = r.unit;
  // Without a unit the plant or bridge holds the arm on its own reflex: the count is in its status.
  const measured = unit ? fixed(r.value, 3) + " " + unit + " beyond " + fixed(r.threshold, 3) + " " + unit
    : "the plant or bridge holds the arm (see its status)";
  el.textContent = "REFLEX " + r.name + (r.joint > 0 ? " on joint " + r.joint : "") + ": " + measured + "; reaction " +
    r.reaction + ". armctl recover, once the cause is gone.";
  el.dataset.reflex = r.name;
  el.dataset.joint = String(r.joint);
  el.dataset.value = String(r.value);
}

function showPlant(p) {
  if (!p) return;
  const links = {
    waiting: "braked, waiting for a controller",
    active: "following the controller",
    timeout: "timed out: zero torque",
    conflict: "conflict, two controllers: braked",
  };
  let text = "model " + p.model + (p.lockstep ? ", lockstep" : ", real time") + "; command link: " +
    (links[p.command_link] ?? p.command_link);
  if (p.message) text += "; " + p.message;
  if (p.age_s > 2) text += " (no status for " + fixed(p.age_s, 0) + " s)";
  byId("plant").textContent = text;
}

function showBridge(b) {
  const el = byId("bridge");
  if (!b || b.age_s > 2) {
    el.textContent = b ? "no bridge status for " + fixed(b.age_s, 0) + " s" : "no bridge running";
    return;
  }
  el.replaceChildren();
  const head = document.createElement("p");
  head.textContent = b.state + " · " + b.protocol + " on " + b.can_interface + " · bus load " +
    fixed(b.bus_load * 100, 1) + " %" + (b.message ? " · " + b.message : "") +
    (b.last_error_frame ? " · last error frame: " + b.last_error_frame : "");
  head.className = b.state === "fault" ? "error" : "";
  const table = document.createElement("table");
  const header = table.insertRow();
  for (const h of ["node", "axis state", "errors"]) {
    const th = document.createElement("th");
    th.textContent = h;
    header.appendChild(th);
  }
  for (const axis of b.axes) {
    const row = table.insertRow();
    for (const v of [String(axis.node_id), axis.state, axis.error_text || "none"]) row.insertCell().textContent = v;
  }
  el.append(head, table);
}

export function showFrame(view, frame) {
  showJoints(frame.state, frame.controller);
  showController(view, frame);
  showPlant(frame.plant);
  showBridge(frame.bridge);
}
