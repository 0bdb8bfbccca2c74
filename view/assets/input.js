// The operator's input: a click in the workspace sends a pose target there, with the form's α and elbow; the
// joint form sends a joint target, in degrees.
import { byId } from "./dom.js";
import { rad } from "./format.js";
import { sendTarget, showResult } from "./requests.js";

export function listenToOperator(view, canvas, workspace) {
  canvas.addEventListener("click", (event) => {
    if (!view.hello || !view.hello.control) {
      showResult("this view only watches: start arm-view with --control to send targets", true);
      return;
    }
    const [x, y] = workspace.clientToWorld(event.clientX, event.clientY);
    const alphaDeg = Number(byId("alpha").value) || 0;
    const elbow = byId("elbow").value;
    sendTarget(view, { type: "pose_target", x, y, alpha: rad(alphaDeg), elbow },
      "x " + x.toFixed(4) + " m, y " + y.toFixed(4) + " m, α " + alphaDeg.toFixed(1) + "°, elbow " + elbow);
  });

  byId("pose-form").addEventListener("submit", (event) => event.preventDefault());
  byId("joint-form").addEventListener("submit", (event) => {
    event.preventDefault();
    const q = [1, 2, 3].map((n) => Number(byId("jq" + n).value));
    if (q.some((v) => !Number.isFinite(v))) {
      showResult("each joint angle must be a number of degrees", true);
      return;
    }
    sendTarget(view, { type: "joint_target", q: q.map(rad) }, "joints " + q.map((v) => v.toFixed(1) + "°").join(", "));
  });
}
