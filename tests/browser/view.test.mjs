// arm-view in a real browser: Debian's chromium, driven by playwright-core, against the real arm-plant
// (lockstep), arm-controller and arm-view --control on a private LCM URL. lcm_tap prints what is on LCM, so the
// test sees the target a click sends, the state the page should draw, and the controller's answer.
//
// ctest sets ARM_BUILD_DIR, ARM_CONFIG, ARM_LCM_PORT and ARM_ARTIFACT_DIR (tests/browser/CMakeLists.txt).
import { test } from "node:test";
import assert from "node:assert/strict";
import { spawn } from "node:child_process";
import { createWriteStream, mkdirSync } from "node:fs";
import { createInterface } from "node:readline";
import { chromium } from "playwright-core";

const build = process.env.ARM_BUILD_DIR;
const config = process.env.ARM_CONFIG;
const port = Number(process.env.ARM_LCM_PORT) + Number(process.env.ARM_TEST_PORT_OFFSET ?? 0);
const artifacts = process.env.ARM_ARTIFACT_DIR;
const chromiumPath = process.env.ARM_CHROMIUM ?? "/usr/bin/chromium";
const lcmUrl = `udpm://239.255.76.67:${port}?ttl=0`;
const TIMEOUT_MS = 120_000;  // bounds a failing step only; nothing asserts on how fast the machine is
const POLL_MS = 100;

// A process whose output goes to ARTIFACTS/NAME.log; `lines` gets each line it prints (the logs are on stderr).
function start(name, argv, lines) {
  const child = spawn(argv[0], argv.slice(1), { stdio: ["ignore", "pipe", "pipe"] });
  const log = createWriteStream(`${artifacts}/${name}.log`);
  for (const stream of [child.stdout, child.stderr]) {
    createInterface({ input: stream }).on("line", (line) => {
      log.write(line + "\n");
      if (lines) lines(line);
    });
  }
  return child;
}

// Everything lcm_tap heard, and a way to wait for a message.
class Tap {
  constructor() {
    this.messages = [];
    this.waiters = [];
  }
  add(line) {
    let message;
    try {
      message = JSON.parse(line);
    } catch {
      return;
    }
    this.messages.push(message);
    this.waiters = this.waiters.filter((w) => !(w.match(message) && (w.resolve(message), true)));
  }
  // The first message from now on (or already heard, with `seen`) that matches.
  next(match, what, { seen = false } = {}) {
    if (seen) {
      const found = this.messages.find(match);
      if (found) return Promise.resolve(found);
    }
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => reject(new Error(`no ${what} on LCM within ${TIMEOUT_MS} ms`)), TIMEOUT_MS);
      this.waiters.push({ match, resolve: (m) => (clearTimeout(timer), resolve(m)) });
    });
  }
  last(channel) {
    for (let i = this.messages.length - 1; i >= 0; i--) if (this.messages[i].channel === channel) return this.messages[i];
    return null;
  }
}

// Until fn(arg), evaluated in the page, holds; asked from here every 100 ms.
async function until(page, fn, arg) {
  const deadline = Date.now() + TIMEOUT_MS;
  for (;;) {
    if (await page.evaluate(fn, arg)) return;
    if (Date.now() > deadline) throw new Error(`the page never got there: ${fn}`);
    await new Promise((resolve) => setTimeout(resolve, POLL_MS));
  }
}

async function pageAngles(page) {
  return page.evaluate(() => [1, 2, 3].map((n) => Number(document.getElementById("q" + n).dataset.value)));
}

// Where the point (x, y) in metres is on the page, worked out here from what the page shows and from the
// geometry arm-view greets it with, not with the page's own mapping: the workspace spans 1.12 times the tool's
// reach either side of the base, at the canvas's centre, y up, inside the canvas's border.
async function workspaceGeometry(page) {
  return page.evaluate(() => {
    const canvas = document.getElementById("workspace");
    const r = canvas.getBoundingClientRect();
    return { left: r.left + canvas.clientLeft, top: r.top + canvas.clientTop, width: canvas.clientWidth,
      height: canvas.clientHeight, reach: window.armView.hello.tool_reach_m };
  });
}
function clientPoint(g, x, y) {
  const half = g.reach * 1.12;  // metres from the centre to the canvas's edge
  return { x: g.left + g.width * (0.5 + x / (2 * half)), y: g.top + g.height * (0.5 - y / (2 * half)) };
}
// Clicks the workspace at (x, y) metres, as the operator would. Returns one CSS pixel in metres: how far the
// target may be from the point aimed at.
async function clickAt(page, x, y) {
  const g = await workspaceGeometry(page);
  const point = clientPoint(g, x, y);
  await page.mouse.click(point.x, point.y);
  return (2 * g.reach * 1.12) / g.width;
}

test("arm-view in a real browser", { timeout: 420_000 }, async (t) => {
  assert.ok(build && config && artifacts && port, "run through ctest: ARM_BUILD_DIR, ARM_CONFIG, ARM_LCM_PORT, ARM_ARTIFACT_DIR");
  mkdirSync(artifacts, { recursive: true });
  const common = ["--lcm-url", lcmUrl, "--config", config];
  const tap = new Tap();
  const children = [];
  let browser;
  // A process that dies unasked fails the step at once, naming it, instead of every later wait timing out.
  let died;
  const death = new Promise((_, reject) => (died = reject));
  death.catch(() => {});
  const watch = (name, child) => {
    child.on("exit", (code, signal) => {
      if (!child.stopping) died(new Error(`${name} exited (${signal ?? code}): see ${artifacts}/${name}.log`));
    });
    children.push(child);
    return child;
  };
  const guard = (promise) => Promise.race([promise, death]);
  t.after(async () => {
    if (browser) await browser.close();
    const exits = children.filter((c) => c.exitCode === null && c.signalCode === null)
      .map((c) => new Promise((resolve) => c.on("exit", resolve)));
    for (const child of children) {
      child.stopping = true;
      child.kill("SIGTERM");
    }
    await Promise.all(exits);
  });

  watch("lcm_tap", start("lcm_tap", [`${build}/tests/browser/lcm_tap`, lcmUrl], (line) => tap.add(line)));
  // In lockstep the plant and the controller answer each other as fast as they can, two busy processes on a
  // machine of two cores: niced, they leave the browser and the view the time to draw (without, a page's
  // script ran up to 20 s late here).
  const lowly = ["nice", "-n", "19"];
  // A wall below the tool's way (y = -0.05 m, free space above it), for the reflex's step.
  const wall = ["--set", "plant.obstacle.enabled=true", "--set", "plant.obstacle.point_m=[0.3, -0.05]",
    "--set", "plant.obstacle.normal=[0.0, 1.0]"];
  const plant = watch("plant", start("plant", [...lowly, `${build}/plant/arm-plant`, ...common, "--lockstep", ...wall]));
  // Simulated time waits for both in lockstep; the state timeout (50 ms, for a free-running loop) would take a
  // niced plant on a busy machine for a dead one, as tests/integration's ArmSystem says of its lockstep arms.
  const patient = ["--set", "controller.state_timeout_ms=1000"];
  const controller = watch("controller", start("controller",
    [...lowly, `${build}/controller/arm-controller`, ...common, ...patient]));
  const viewUrl = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error("arm-view printed no URL")), TIMEOUT_MS);
    const view = start("view", [`${build}/view/arm-view`, ...common, "--listen", "127.0.0.1:0", "--control"], (line) => {
      const match = line.match(/serving (http:\/\/127\.0\.0\.1:\d+\/)/);
      if (match) {
        clearTimeout(timer);
        resolve(match[1]);
      }
    });
    watch("view", view);
    death.catch(reject);
  });

  browser = await chromium.launch({
    executablePath: chromiumPath,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
      "--disable-component-update", "--disable-sync"],
  });
  const page = await browser.newPage({ viewport: { width: 1280, height: 1000 } });
  const pageErrors = [];
  page.on("pageerror", (error) => pageErrors.push(error.message));
  await page.goto(viewUrl);

  // What the page holds, for a failing step's message.
  const pageState = () => page.evaluate(() => JSON.stringify({
    hello: Boolean(window.armView.hello), frame: window.armView.frame && window.armView.frame.seq,
    socket: window.armView.socket && window.armView.socket.readyState, stale: window.armView.stale,
    connection: document.getElementById("connection").textContent, result: document.getElementById("request-result").textContent,
  })).catch((e) => `(the page did not answer: ${e.message})`);
  const step = (name, body) => t.test(name, async () => {
    try {
      await body();
    } catch (error) {
      error.message += `\n  the page: ${await pageState()}`;
      throw error;
    }
  });

  await step("the page loads and shows live data", async () => {
    await guard(until(page, () => document.getElementById("q1").dataset.value !== undefined));
    await guard(until(page, () => !window.armView.stale));
    assert.equal(await page.textContent("#connection"), "connected");
    assert.equal(await page.isHidden("#stale"), true);
    assert.match(await page.textContent("#control-note"), /click in the workspace sends a pose target/);
    const state = await guard(tap.next((m) => m.channel === "ARM_STATE", "ARM_STATE", { seen: true }));
    assert.equal(state.q.length, 3);
  });

  await step("a click in the workspace sends an ARM_TARGET there, and the arm reaches it", async () => {
    await page.fill("#alpha", "30");
    await page.selectOption("#elbow", "up");
    const aim = { x: 0.22, y: 0.12 };
    const sent = tap.next((m) => m.channel === "ARM_TARGET", "ARM_TARGET");
    const tolerance = await clickAt(page, aim.x, aim.y);
    const target = await guard(sent);
    assert.ok(Math.abs(target.x - aim.x) <= tolerance, `x ${target.x} is not within one pixel (${tolerance} m) of ${aim.x}`);
    assert.ok(Math.abs(target.y - aim.y) <= tolerance, `y ${target.y} is not within one pixel of ${aim.y}`);
    assert.ok(Math.abs(target.alpha - Math.PI / 6) < 1e-12, `alpha ${target.alpha}`);
    assert.equal(target.elbow, 1);  // ELBOW_UP

    const held = await guard(tap.next((m) => m.channel === "ARM_CONTROLLER_STATUS" && m.target_utime === target.utime &&
      m.mode === "holding", "the controller holding the target"));
    assert.ok(Math.hypot(held.tool_pose[0] - target.x, held.tool_pose[1] - target.y) < 1e-3,
      `the tool is at ${held.tool_pose}, the target at ${target.x}, ${target.y}`);
    await guard(until(page, () => /^reached/.test(document.getElementById("request-result").textContent)));

    // The angles the page draws are the arm's: the newest state on LCM, the arm at rest.
    await page.waitForTimeout(300);
    const drawn = await pageAngles(page);
    const onLcm = tap.last("ARM_STATE").q;
    for (let i = 0; i < 3; i++) {
      assert.ok(Math.abs(drawn[i] - onLcm[i]) < 1e-3, `joint ${i + 1}: the page shows ${drawn[i]}, LCM has ${onLcm[i]}`);
    }
    const text = await page.textContent("#q1");
    assert.match(text, /^-?\d+\.\d\d°$/);
    assert.ok(Math.abs(Number(text.replace("°", "")) - (onLcm[0] * 180) / Math.PI) < 0.01, `#q1 reads ${text}`);
    await page.screenshot({ path: `${artifacts}/arm-view.png` });
  });

  await step("the page shows the operator's speed override", async () => {
    const armctl = start("armctl-speed", [`${build}/tools/armctl`, ...common, "speed", "40"]);
    const code = await new Promise((resolve) => armctl.on("exit", resolve));
    assert.equal(code, 0, "armctl speed 40");
    await guard(until(page, () => document.getElementById("motion-line").dataset.override === "0.4"));
    assert.match(await page.textContent("#motion-line"), /^speed override 40 %/);
  });

  await step("an unreachable click shows the controller's reason", async () => {
    const sent = tap.next((m) => m.channel === "ARM_TARGET", "ARM_TARGET");
    await clickAt(page, 0.44, 0.0);
    const target = await guard(sent);
    await guard(tap.next((m) => m.channel === "ARM_CONTROLLER_STATUS" && m.last_rejected_utime === target.utime, "the rejection",
      { seen: true }));
    await guard(until(page, () => /^rejected: out of reach/.test(document.getElementById("request-result").textContent)));
    assert.match(await page.textContent("#rejection"), /out of reach/);
  });

  await step("a reflex shows in red, named with its joint, value, unit and reaction, until armctl recover", async () => {
    const exit = (child) => new Promise((resolve) => child.on("exit", resolve));
    const move = start("armctl-wall", [`${build}/tools/armctl`, ...common, "move", "0.30", "-0.15", "0", "--timeout", "60"]);
    assert.equal(await guard(exit(move)), 4, "armctl move through the wall exits 4, naming the reflex");
    const tripped = await guard(tap.next((m) => m.channel === "ARM_CONTROLLER_STATUS" && m.reflex !== "",
      "a reflex in the controller's status", { seen: true }));
    await guard(until(page, () => !document.getElementById("reflex").hidden));
    assert.equal(await page.getAttribute("#reflex", "data-reflex"), tripped.reflex);
    assert.equal(Number(await page.getAttribute("#reflex", "data-joint")), tripped.reflex_joint);
    assert.equal(Number(await page.getAttribute("#reflex", "data-value")), tripped.reflex_value);
    const text = await page.textContent("#reflex");
    const where = tripped.reflex_joint > 0 ? ` on joint ${tripped.reflex_joint}` : "";
    assert.ok(text.startsWith(`REFLEX ${tripped.reflex}${where}: `), text);
    assert.ok(text.includes(` ${tripped.reflex_unit} beyond `), `${text} (unit ${tripped.reflex_unit})`);
    assert.ok(text.includes(`reaction ${tripped.reflex_reaction}`), text);
    assert.match(await page.getAttribute("#reflex", "class"), /reflex/);
    // The arm is drawn in red from the same frame: the page's frame carries the reflex, and the mode reads fault.
    assert.equal(await page.evaluate(() => window.armView.frame.controller.reflex.name), tripped.reflex);
    await guard(until(page, () => document.getElementById("mode").textContent.startsWith("fault")));
    await page.screenshot({ path: `${artifacts}/arm-view-reflex.png` });

    // Refused while the arm moves or touches the wall; taken once it rests: the red line goes.
    const deadline = Date.now() + TIMEOUT_MS;
    for (;;) {
      if (await guard(exit(start("armctl-recover", [`${build}/tools/armctl`, ...common, "recover"]))) === 0) break;
      assert.ok(Date.now() < deadline, "armctl recover was refused for too long");
      await new Promise((resolve) => setTimeout(resolve, 200));
    }
    await guard(until(page, () => document.getElementById("reflex").hidden));
  });

  await step("when the controller dies its last status is not shown as news", async () => {
    controller.stopping = true;
    controller.kill("SIGKILL");
    await guard(until(page, () => /^no controller status for \d+ s$/.test(document.getElementById("mode").textContent)));
    assert.match(await page.getAttribute("#mode", "class"), /bad/);
  });

  await step("when the plant dies the page says the data is stale and greys the arm", async () => {
    plant.stopping = true;
    plant.kill("SIGKILL");
    await guard(until(page, () => window.armView.stale));
    await guard(until(page, () => /^no data for \d+\.\d s$/.test(document.getElementById("stale").textContent)));
    assert.equal(await page.isVisible("#stale"), true);
    assert.equal(await page.getAttribute("#workspace", "data-stale"), "true");
    assert.equal(await page.evaluate(() => document.body.classList.contains("stale")), true);
    // The age grows: the page never shows a frozen arm as live.
    const first = Number((await page.textContent("#stale")).match(/[\d.]+/)[0]);
    const staleFor = (before) => Number(document.getElementById("stale").textContent.match(/[\d.]+/)[0]) > before + 0.5;
    await guard(until(page, staleFor, first));
    await page.screenshot({ path: `${artifacts}/arm-view-stale.png` });
  });

  assert.deepEqual(pageErrors, [], "the page's script threw");
});
