// The workspace canvas: the arm to scale, in metres with y up, on its grid and reach circles, with its trail, its
// target and the controller's reference, the external torque at the joints, and the arm in red after a reflex. It
// also maps between metres and the page's pixels, both ways.
import { liveController, shade } from "./stale.js";

export function createWorkspace(canvas, view) {
  const ctx = canvas.getContext("2d");

  // Metres to canvas pixels and back, y up.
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
    line([tool, [tool[0] + axis * Math.cos(alpha), tool[1] + axis * Math.sin(alpha)]], shade(view, "#dc2626"), 2);
    line([tool, [tool[0] - axis * Math.sin(alpha), tool[1] + axis * Math.cos(alpha)]], shade(view, "#16a34a"), 2);
    circle(tool[0], tool[1], 3, colour);
  }

  // The external torque the controller estimates, as an arc at each joint: its length the torque against the
  // largest one (a full half-turn), its sense the torque's; red once contact is flagged.
  function drawExternalTorque(points, c) {
    if (!c || !c.external_torque || c.external_torque.length !== 3) return;
    const largest = Math.max(...c.external_torque.map(Math.abs));
    if (largest < 1e-3) return;
    ctx.strokeStyle = shade(view, c.contact ? "#dc2626" : "#f97316");
    ctx.lineWidth = 4;
    for (let i = 0; i < 3; i++) {
      const tau = c.external_torque[i];
      if (Math.abs(tau) < 1e-3) continue;
      const [px, py] = toPixel(points[i][0], points[i][1]);
      const sweep = (Math.PI * tau) / largest;  // counter-clockwise positive, as the joint angles
      ctx.beginPath();
      ctx.arc(px, py, 16, 0, -sweep, sweep > 0);  // the canvas's y points down: its angles turn clockwise
      ctx.stroke();
    }
  }

  function drawTarget(c) {
    if (!c || c.target_type === "none") return;
    const colour = shade(view, "#7c3aed");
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

  return {
    // The greeting's reach sets the scale: 1.12 times the reach either side of the base, at the centre.
    fit(hello) {
      const reach = hello.tool_reach_m * 1.12;
      view.mapping = { scale: canvas.width / (2 * reach), cx: canvas.width / 2, cy: canvas.height / 2 };
    },

    draw() {
      ctx.clearRect(0, 0, canvas.width, canvas.height);
      if (!view.hello) return;
      drawGrid();
      const f = view.frame;
      const c = liveController(view, f);
      if (view.trail.length > 1) line(view.trail.map((p) => [p.x, p.y]), shade(view, "#f59e0b"), 3);
      drawTarget(c);
      drawBase();
      if (f && f.state) drawArm(f.state.points, f.state.tool[2], shade(view, c && c.reflex ? "#b91c1c" : "#1f2937"), 9);
      if (f && f.state) drawExternalTorque(f.state.points, c);
      // The reference over the arm, thin: where the controller wants it now, visible even when they nearly agree.
      if (c && c.target_type !== "none") line(c.reference_points, shade(view, "#a78bfa"), 3);
    },

    // Where (x, y) in metres is on the screen, in CSS pixels of the page.
    worldToClient(x, y) {
      const [px, py] = toPixel(x, y);
      const box = contentBox();
      return { x: box.left + (px * box.width) / canvas.width, y: box.top + (py * box.height) / canvas.height };
    },

    // The point in metres under (clientX, clientY), CSS pixels of the page.
    clientToWorld(clientX, clientY) {
      const box = contentBox();
      const px = ((clientX - box.left) * canvas.width) / box.width;
      const py = ((clientY - box.top) * canvas.height) / box.height;
      return toWorld(px, py);
    },
  };
}
