// The strip charts: each joint's angle against its reference, and the torques, over the view's chart span,
// from view.history.
import { deg } from "./format.js";
import { shade } from "./stale.js";

const JOINT_COLOURS = ["#2563eb", "#dc2626", "#059669"];

function drawChart(view, chart, series, unit) {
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
    c.strokeStyle = shade(view, s.colour);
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

export function drawCharts(view, angleChart, torqueChart) {
  const h = view.history;
  const angles = [];
  const torques = [];
  for (let i = 0; i < 3; i++) {
    angles.push({ colour: JOINT_COLOURS[i], points: h.map((p) => [p.t, deg(p.q[i])]) });
    angles.push({ colour: JOINT_COLOURS[i], dash: [4, 3], points: h.map((p) => [p.t, p.qRef ? deg(p.qRef[i]) : NaN]) });
    torques.push({ colour: JOINT_COLOURS[i], points: h.map((p) => [p.t, p.tau[i]]) });
  }
  drawChart(view, angleChart, angles, "°");
  drawChart(view, torqueChart, torques, "");
}
