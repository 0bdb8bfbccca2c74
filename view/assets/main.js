// arm-view's page: draws the frames the view sends over its WebSocket, and sends the targets the operator asks
// for. Everything it draws is also in window.armView, and each number on the page in readable text. This module
// holds the page's one state and wires the others to it; none of them keeps state of its own.
import { byId, setBadge } from "./dom.js";
import { drawCharts } from "./charts.js";
import { createWorkspace } from "./canvas.js";
import { recordFrame } from "./history.js";
import { listenToOperator } from "./input.js";
import { showFrame, showHello } from "./panel.js";
import { followSent, onReply } from "./requests.js";
import { connectSocket } from "./socket.js";
import { nowS, updateStale } from "./stale.js";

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

const canvas = byId("workspace");
const workspace = createWorkspace(canvas, view);
view.worldToClient = workspace.worldToClient;

function draw() {
  workspace.draw();
  if (view.hello) drawCharts(view, byId("angle-chart"), byId("torque-chart"));
}

listenToOperator(view, canvas, workspace);
setInterval(() => {
  updateStale(view, canvas);
  if (view.stale) draw();
}, 250);
connectSocket(view, {
  open: () => setBadge(byId("connection"), "connected", "ok"),
  close: () => setBadge(byId("connection"), "view unreachable: retrying", "bad"),
  hello: (hello) => {
    view.hello = hello;
    workspace.fit(hello);
    showHello(hello, canvas);
  },
  frame: (frame) => {
    view.frame = frame;
    view.frameAt = nowS();
    recordFrame(view, frame, view.frameAt);
    showFrame(view, frame);
    followSent(view, frame);
    updateStale(view, canvas);
    draw();
  },
  reply: (reply) => onReply(view, reply),
});
