// What the page keeps of past frames: the tool's trail for the workspace and the joints' history for the charts,
// each as long as the view's greeting says.
export function recordFrame(view, frame, t) {
  const s = frame.state;
  if (s && s.age_s < view.hello.stale_after_s) {
    const tool = s.points[3];
    view.trail.push({ t, x: tool[0], y: tool[1] });
    const c = frame.controller;
    view.history.push({ t, q: s.q, qRef: c ? c.q_ref : null, tau: s.tau });
  }
  while (view.trail.length && view.trail[0].t < t - view.hello.trail_s) view.trail.shift();
  while (view.history.length && view.history[0].t < t - view.hello.chart_s) view.history.shift();
}
