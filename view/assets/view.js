// arm-view's page: draws the frames the view sends over its WebSocket, and sends the targets the operator asks
// for. Everything it draws is also in window.armView, and each number on the page in readable text.
"use strict";
(() => {
  const $ = (id) => document.getElementById(id);
  const deg = (rad) => (rad * 180) / Math.PI;
  const rad = (d) => (d * Math.PI) / 180;
  const fixed = (v, digits) => (typeof v === "number" && Number.isFinite(v) ? v.toFixed(digits) : "–");
  const JOINT_COLOURS = ["#2563eb", "#dc2626", "#059669"];
  const GREY = "#9ca3af";
  const CONTROLLER_STALE_S = 1.0;  // its status comes at 20 Hz or more

  const view = {
    hello: null,          // what does not change: geometry, limits, control, rates
    frame: null,          // the newest frame
    frameAt: 0,           // when it came, performance.now() in s
    socket: null,
    trail: [],            // {t, x, y} of the tool
    history: [],          // {t, q, qRef, tau} for the strip charts
    sent: null,           // the target this page sent last: {id, kind, text}
    stale: true,
    mapping: { scale: 1, cx: 0, cy: 0 },
  };
  window.armView = view;

  const now = () => performance.now() / 1000;

  // Workspace mapping, metres to canvas pixels, y up.
  const canvas = $("workspace");
  const ctx = canvas.getContext("2d");
  function toPixel(x, y) {
    const m = view.mapping;
    return [m.cx + x * m.scale, m.cy - y * m.scale];
  }
  function toWorld(px, py) {
    const m = view.mapping;
    return [(px - m.cx) / m.scale, (m.cy - py) / m.scale];
  }
  // The canvas's content box on the page, in CSS pixels: inside its border, where its pixels are drawn.
  function contentBox() {
    const r = canvas.getBoundingClientRect();
    return { left: r.left + canvas.clientLeft, top: r.top + canvas.clientTop, width: canvas.clientWidth,
      height: canvas.clientHeight };
  }
  // Where (x, y) in metres is on the screen, in CSS pixels of the page.
  view.worldToClient = (x, y) => {
    const [px, py] = toPixel(x, y);
    const box = contentBox();
    return { x: box.left + (px * box.width) / canvas.width, y: box.top + (py * box.height) / canvas.height };
  };

  function setBadge(el, text, kind) {
    el.textContent = text;
    el.className = "badge" + (kind ? " " + kind : "");
  }

  // --- the socket ---
  function connect() {
    const ws = new WebSocket((location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/ws");
    view.socket = ws;
    ws.onopen = () => setBadge($("connection"), "connected", "ok");
    ws.onmessage = (event) => {
      let message;
      try {
        message = JSON.parse(event.data);
      } catch (e) {
        return;
      }
      if (message.type === "hello") onHello(message);
      else if (message.type === "frame") onFrame(message);
      else if (message.type === "reply") onReply(message);
    };
    ws.onclose = () => {
      view.socket = null;
      setBadge($("connection"), "view unreachable: retrying", "bad");
      setTimeout(connect, 1000);
    };
  }

  function send(request, text) {
    if (!view.socket || view.socket.readyState !== WebSocket.OPEN) {
      showResult("not sent: the view is not reachable", true);
      return;
    }
    view.sent = { id: 0, kind: request.type, text };
    view.socket.send(JSON.stringify(request));
    showResult("sending " + text + " …", false);
  }

  function showResult(text, error) {
    const el = $("request-result");
    el.textContent = text;
    el.className = error ? "error" : "";
  }

  // --- messages ---
  function onHello(hello) {
    view.hello = hello;
    const reach = hello.tool_reach_m * 1.12;
    view.mapping = { scale: canvas.width / (2 * reach), cx: canvas.width / 2, cy: canvas.height / 2 };
    $("arm-name").textContent = hello.channel_prefix ? "arm " + hello.channel_prefix : "channels " + hello.channels.state;
    for (const el of document.querySelectorAll(".chart-span")) el.textContent = String(hello.chart_s);
    const controls = document.querySelectorAll("#pose-form input, #pose-form select, #joint-form input, #joint-form button");
    for (const el of controls) el.disabled = !hello.control;
    $("control-note").textContent = hello.control
      ? "A click in the workspace sends a pose target there, with this α and elbow."
      : "This view only watches: start arm-view with --control to send targets.";
    $("control-note").className = hello.control ? "hint" : "error";
    $("workspace-hint").textContent = hello.control ? "click to send the tool there" : "watching only";
    canvas.dataset.control = String(hello.control);
  }

  function onFrame(frame) {
    view.frame = frame;
    view.frameAt = now();
    const t = view.frameAt;
    const s = frame.state;
    if (s && s.age_s < view.hello.stale_after_s) {
      const tool = s.points[3];
      view.trail.push({ t, x: tool[0], y: tool[1] });
      const c = frame.controller;
      view.history.push({ t, q: s.q, qRef: c ? c.q_ref : null, tau: s.tau });
    }
    while (view.trail.length && view.trail[0].t < t - view.hello.trail_s) view.trail.shift();
    while (view.history.length && view.history[0].t < t - view.hello.chart_s) view.history.shift();
    updateText(frame);
    followSent(frame);
    updateStale();
    draw();
  }

  function onReply(reply) {
    if (!reply.ok) {
      showResult("refused: " + reply.message, true);
      if (view.sent) view.sent.id = -1;
      return;
    }
    if (view.sent) view.sent.id = reply.id;
    showResult("sent target " + reply.id + ": " + reply.message.replace(/^sent /, ""), false);
  }

  // The controller's status, or null when it is older than a state may be: a dead controller's last word is not news.
  function liveController(frame) {
    const c = frame && frame.controller;
    if (!c || !view.hello) return null;
    return c.age_s + (now() - view.frameAt) > CONTROLLER_STALE_S ? null : c;
  }

  // What became of the target this page sent.
  function followSent(frame) {
    const sent = view.sent;
    const c = liveController(frame);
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

  // --- text ---
  function cell(id, valueRad, text) {
    const el = $(id);
    el.textContent = text;
    if (valueRad === undefined) delete el.dataset.value;
    else el.dataset.value = String(valueRad);
  }

  function updateText(frame) {
    const s = frame.state;
    const c = frame.controller;
    for (let i = 0; i < 3; i++) {
      const n = i + 1;
      if (s) {
        cell("q" + n, s.q[i], fixed(deg(s.q[i]), 2) + "°");
        cell("w" + n, s.w[i], fixed(deg(s.w[i]), 1) + "°/s");
        cell("tau" + n, s.tau[i], fixed(s.tau[i], 3) + " N·m");
      }
      if (c) cell("qref" + n, c.q_ref[i], fixed(deg(c.q_ref[i]), 2) + "°");
    }
    $("tool-pose").textContent = s
      ? "tool x " + fixed(s.tool[0], 4) + " m, y " + fixed(s.tool[1], 4) + " m, α " + fixed(deg(s.tool[2]), 2) + "°"
      : "no ARM_STATE yet";

    if (c && !liveController(frame)) {
      setBadge($("mode"), "no controller status for " + fixed(c.age_s + (now() - view.frameAt), 0) + " s", "bad");
    } else if (c) {
      const kinds = { holding: "ok", moving: "ok", idle: "", rejected: "bad", fault: "bad" };
      setBadge($("mode"), c.mode, kinds[c.mode] ?? "warn");
      $("controller-message").textContent = c.message || "";
      let line = "no target";
      if (c.target_type === "pose") {
        line = "target x " + fixed(c.target_pose[0], 4) + " m, y " + fixed(c.target_pose[1], 4) + " m, α " +
          fixed(deg(c.target_pose[2]), 2) + "°, elbow " + c.target_elbow;
      } else if (c.target_type === "joint") {
        line = "target joints " + c.target_q.map((q) => fixed(deg(q), 2) + "°").join(", ");
      } else if (c.target_type === "program") {
        line = "program " + (c.program_name ? "“" + c.program_name + "” " : "") + "move " + c.program_move + " of " +
          c.program_moves + ": to x " + fixed(c.target_pose[0], 4) + " m, y " + fixed(c.target_pose[1], 4) + " m";
      }
      if (c.target_type !== "none") line += "; progress " + fixed(c.progress * 100, 0) + " %";
      $("target-line").textContent = line;
      // The operator's layer: the override, the rate the path plays at now, and a stop or pause under way.
      let motion = "speed override " + fixed(c.speed_override * 100, 0) + " %";
      if (Math.abs(c.speed_rate - c.speed_override) > 1e-6) motion += " (now " + fixed(c.speed_rate * 100, 0) + " %)";
      if (c.motion_state && c.motion_state !== "running") motion += "; " + c.motion_state;
      $("motion-line").textContent = motion;
      $("motion-line").dataset.state = c.motion_state || "running";
      $("motion-line").dataset.override = String(c.speed_override);
      $("rejection").textContent = c.last_rejected_utime ? "last rejected target: " + c.last_rejection : "";
    }

    const p = frame.plant;
    if (p) {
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
      $("plant").textContent = text;
    }
    updateBridge(frame.bridge);
  }

  function updateBridge(b) {
    const el = $("bridge");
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

  // --- stale data ---
  function updateStale() {
    if (!view.hello) return;
    const frame = view.frame;
    const sinceFrame = now() - view.frameAt;
    let age = Infinity;
    if (frame && frame.state) age = frame.state.age_s + sinceFrame;
    const stale = !frame || !frame.state || age > view.hello.stale_after_s;
    view.stale = stale;
    document.body.classList.toggle("stale", stale);
    canvas.dataset.stale = String(stale);
    const el = $("stale");
    el.hidden = !stale;
    if (stale) {
      el.textContent = Number.isFinite(age) ? "no data for " + fixed(age, 1) + " s" : "no data: nothing on " +
        view.hello.channels.state + " yet";
    }
  }

  // --- drawing ---
  function line(points, colour, width, dash) {
    if (points.length < 2) return;
    ctx.beginPath();
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.setLineDash(dash || []);
    points.forEach((p, i) => {
      const [px, py] = toPixel(p[0], p[1]);
      if (i === 0) ctx.moveTo(px, py);
      else ctx.lineTo(px, py);
    });
    ctx.stroke();
    ctx.setLineDash([]);
  }

  function circle(x, y, radiusPx, fill, stroke) {
    const [px, py] = toPixel(x, y);
    ctx.beginPath();
    ctx.arc(px, py, radiusPx, 0, 2 * Math.PI);
    if (fill) {
      ctx.fillStyle = fill;
      ctx.fill();
    }
    if (stroke) {
      ctx.strokeStyle = stroke;
      ctx.lineWidth = 1.5;
      ctx.stroke();
    }
  }

  function drawGrid() {
    const h = view.hello;
    const reach = h.tool_reach_m * 1.12;
    const step = reach > 1.5 ? 0.5 : reach > 0.6 ? 0.1 : 0.05;
    ctx.font = "11px system-ui, sans-serif";
    ctx.fillStyle = "#6b7280";
    for (let v = -Math.floor(reach / step) * step; v <= reach + 1e-9; v += step) {
      const major = Math.abs(Math.round(v / step)) % 2 === 0;
      ctx.strokeStyle = Math.abs(v) < 1e-9 ? "#9ca3af" : major ? "#e5e7eb" : "#f3f4f6";
      ctx.lineWidth = 1;
      ctx.beginPath();
      let [px, py] = toPixel(v, -reach);
      ctx.moveTo(px, py);
      [px, py] = toPixel(v, reach);
      ctx.lineTo(px, py);
      [px, py] = toPixel(-reach, v);
      ctx.moveTo(px, py);
      [px, py] = toPixel(reach, v);
      ctx.lineTo(px, py);
      ctx.stroke();
      if (major && Math.abs(v) > 1e-9) {
        const [lx, ly] = toPixel(v, 0);
        ctx.fillText(v.toFixed(2), lx + 2, ly + 12);
        const [mx, my] = toPixel(0, v);
        ctx.fillText(v.toFixed(2), mx + 3, my - 2);
      }
    }
    ctx.fillText("x [m] →", canvas.width - 56, view.mapping.cy - 6);
    ctx.fillText("↑ y [m]", view.mapping.cx + 6, 14);
    // The reach: the tool's outer circle, and the hole that |L1 - L2| leaves.
    const [ox, oy] = toPixel(0, 0);
    ctx.setLineDash([6, 4]);
    ctx.strokeStyle = "#a5b4fc";
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.arc(ox, oy, h.tool_reach_m * view.mapping.scale, 0, 2 * Math.PI);
    ctx.stroke();
    if (h.inner_reach_m > 1e-6) {
      ctx.beginPath();
      ctx.arc(ox, oy, h.inner_reach_m * view.mapping.scale, 0, 2 * Math.PI);
      ctx.stroke();
    }
    ctx.setLineDash([]);
  }

  function drawBase() {
    const [px, py] = toPixel(0, 0);
    ctx.fillStyle = "#374151";
    ctx.beginPath();
    ctx.moveTo(px - 14, py + 14);
    ctx.lineTo(px + 14, py + 14);
    ctx.lineTo(px, py);
    ctx.closePath();
    ctx.fill();
  }

  function drawArm(points, alpha, colour, width) {
    line(points, colour, width);
    for (let i = 0; i < 3; i++) circle(points[i][0], points[i][1], width * 0.6, "#ffffff", colour);
    // The tool frame: x along alpha, y at alpha + 90 degrees.
    const tool = points[3];
    const axis = 0.04;
    line([tool, [tool[0] + axis * Math.cos(alpha), tool[1] + axis * Math.sin(alpha)]], view.stale ? GREY : "#dc2626", 2);
    line([tool, [tool[0] - axis * Math.sin(alpha), tool[1] + axis * Math.cos(alpha)]], view.stale ? GREY : "#16a34a", 2);
    circle(tool[0], tool[1], 3, colour);
  }

  function drawTarget(c) {
    if (!c || c.target_type === "none") return;
    const colour = view.stale ? GREY : "#7c3aed";
    if (c.path.length >= 2) line(c.path, colour, 1.5, [5, 4]);
    const [x, y, a] = c.target_pose;
    const [px, py] = toPixel(x, y);
    ctx.strokeStyle = colour;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(px - 8, py);
    ctx.lineTo(px + 8, py);
    ctx.moveTo(px, py - 8);
    ctx.lineTo(px, py + 8);
    ctx.stroke();
    line([[x, y], [x + 0.05 * Math.cos(a), y + 0.05 * Math.sin(a)]], colour, 2);
  }

  function draw() {
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    if (!view.hello) return;
    drawGrid();
    const f = view.frame;
    const c = liveController(f);
    if (view.trail.length > 1) line(view.trail.map((p) => [p.x, p.y]), view.stale ? GREY : "#f59e0b", 3);
    drawTarget(c);
    drawBase();
    if (f && f.state) drawArm(f.state.points, f.state.tool[2], view.stale ? GREY : "#1f2937", 9);
    // The reference over the arm, thin: where the controller wants it now, visible even when they nearly agree.
    if (c && c.target_type !== "none") line(c.reference_points, view.stale ? GREY : "#a78bfa", 3);
    drawCharts();
  }

  function drawChart(chart, series, unit) {
    const c = chart.getContext("2d");
    const W = chart.width;
    const H = chart.height;
    const left = 48;
    c.clearRect(0, 0, W, H);
    const span = view.hello.chart_s;
    const t1 = view.frameAt;
    let lo = Infinity;
    let hi = -Infinity;
    for (const s of series) for (const p of s.points) if (Number.isFinite(p[1])) { lo = Math.min(lo, p[1]); hi = Math.max(hi, p[1]); }
    if (!Number.isFinite(lo)) { lo = -1; hi = 1; }
    // Round ticks: a step of 1, 2 or 5 times a power of ten, about four to the height.
    const raw = Math.max((hi - lo) / 4, 0.25);
    const power = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 5, 10].map((k) => k * power).find((s) => s >= raw);
    const flat = hi - lo < step * 1e-3;  // a flat line gets a step either side
    lo = Math.floor(lo / step) * step - (flat ? step : 0);
    hi = Math.ceil(hi / step) * step + (flat ? step : 0);
    const X = (t) => left + ((t - (t1 - span)) / span) * (W - left - 8);
    const Y = (v) => H - 16 - ((v - lo) / (hi - lo)) * (H - 26);
    c.font = "11px system-ui, sans-serif";
    c.fillStyle = "#6b7280";
    c.strokeStyle = "#e5e7eb";
    c.lineWidth = 1;
    const digits = step < 1 ? 1 : 0;
    const lines = Math.min(Math.round((hi - lo) / step), 20);  // a hostile value must not make this loop forever
    for (let k = 0; k <= lines; k++) {
      const v = lo + k * step;
      c.beginPath();
      c.moveTo(left, Y(v));
      c.lineTo(W, Y(v));
      c.stroke();
      c.fillText(v.toFixed(digits) + unit, 2, Y(v) + 4);
    }
    for (let s = 0; s <= span; s += 2) c.fillText("-" + (span - s) + " s", X(t1 - span + s) - 10, H - 3);
    for (const s of series) {
      c.beginPath();
      c.strokeStyle = view.stale ? GREY : s.colour;
      c.lineWidth = s.dash ? 1.2 : 1.8;
      c.setLineDash(s.dash || []);
      let started = false;
      for (const [t, v] of s.points) {
        if (!Number.isFinite(v)) { started = false; continue; }
        if (!started) c.moveTo(X(t), Y(v));
        else c.lineTo(X(t), Y(v));
        started = true;
      }
      c.stroke();
      c.setLineDash([]);
    }
  }

  function drawCharts() {
    const h = view.history;
    const angles = [];
    const torques = [];
    for (let i = 0; i < 3; i++) {
      angles.push({ colour: JOINT_COLOURS[i], points: h.map((p) => [p.t, deg(p.q[i])]) });
      angles.push({ colour: JOINT_COLOURS[i], dash: [4, 3], points: h.map((p) => [p.t, p.qRef ? deg(p.qRef[i]) : NaN]) });
      torques.push({ colour: JOINT_COLOURS[i], points: h.map((p) => [p.t, p.tau[i]]) });
    }
    drawChart($("angle-chart"), angles, "°");
    drawChart($("torque-chart"), torques, "");
  }

  // --- the operator's input ---
  canvas.addEventListener("click", (event) => {
    if (!view.hello || !view.hello.control) {
      showResult("this view only watches: start arm-view with --control to send targets", true);
      return;
    }
    const box = contentBox();
    const px = ((event.clientX - box.left) * canvas.width) / box.width;
    const py = ((event.clientY - box.top) * canvas.height) / box.height;
    const [x, y] = toWorld(px, py);
    const alphaDeg = Number($("alpha").value) || 0;
    const elbow = $("elbow").value;
    send({ type: "pose_target", x, y, alpha: rad(alphaDeg), elbow },
      "x " + x.toFixed(4) + " m, y " + y.toFixed(4) + " m, α " + alphaDeg.toFixed(1) + "°, elbow " + elbow);
  });

  $("pose-form").addEventListener("submit", (event) => event.preventDefault());
  $("joint-form").addEventListener("submit", (event) => {
    event.preventDefault();
    const q = [1, 2, 3].map((n) => Number($("jq" + n).value));
    if (q.some((v) => !Number.isFinite(v))) {
      showResult("each joint angle must be a number of degrees", true);
      return;
    }
    send({ type: "joint_target", q: q.map(rad) }, "joints " + q.map((v) => v.toFixed(1) + "°").join(", "));
  });

  setInterval(() => {
    updateStale();
    if (view.stale) draw();
  }, 250);
  connect();
})();
