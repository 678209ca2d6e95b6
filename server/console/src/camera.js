// SPDX-License-Identifier: MIT
// The robot's camera in the task view: the latest frame (GET /robot/camera.jpg) streamed at
// the task's control rate (10 to 30 frames a second), the servo features and constraint
// lines (GET /robot/servo) drawn over it, and each constraint's error norm plotted over the
// last HISTORY samples (fixed ring buffers: memory stays flat however long the task runs).
import { h } from './common.js';

const HISTORY = 300;
const COLOURS = ['#ff3b30', '#34c759', '#0a84ff', '#ffcc00', '#bf5af2', '#64d2ff'];

/// Node types that move the robot: a task with one of them gets the camera panel.
export const ROBOT_NODES = ['Servo', 'Approach', 'Grasp', 'Release', 'Retreat'];

/// A constraint's error norm as shown; a dash while its features are not measured (the
/// controller reports no rows then, which is not an error of 0).
function norm(error) {
  return error.length ? Math.hypot(...error).toFixed(1) : '–';
}

export function cameraPanel(rateHz) {
  const frame = h('canvas', { id: 'camera', width: 640, height: 480, style: 'max-width:100%;background:#222' });
  const plot = h('canvas', { id: 'error-plot', width: 640, height: 200, style: 'max-width:100%;background:#fff;border:1px solid #d9dee4' });
  const caption = h('p', { class: 'muted', id: 'camera-caption' }, 'waiting for a frame…');
  const legend = h('div', { class: 'legend', id: 'error-legend' });
  const el = h('div', { class: 'panel', id: 'camera-panel' },
    h('h2', {}, 'Camera, servo features and constraint errors'),
    h('div', { class: 'row' }, h('div', {}, frame, caption), h('div', { class: 'grow' }, h('h3', {}, 'Error norm per constraint (px)'), plot, legend)));
  // The tick rate, but at least 10 frames a second (the controller steps between ticks) and at
  // most 30.
  const period = Math.min(100, Math.max(1000 / Math.max(rateHz || 1, 0.1), 33));
  const series = new Map(); // description -> {values: Float64Array ring, next, count}
  let running = false;
  let frames = 0;

  function record(constraints) {
    for (const c of constraints) {
      if (!c.error.length) continue; // no error yet (a feature not in view): no sample
      let s = series.get(c.description);
      if (!s) {
        if (series.size >= COLOURS.length * 2) continue; // a bounded number of lines
        s = { values: new Float64Array(HISTORY), next: 0, count: 0, colour: COLOURS[series.size % COLOURS.length] };
        series.set(c.description, s);
      }
      s.values[s.next] = Math.hypot(...c.error);
      s.next = (s.next + 1) % HISTORY;
      s.count = Math.min(s.count + 1, HISTORY);
    }
  }

  function drawPlot() {
    const g = plot.getContext('2d');
    g.clearRect(0, 0, plot.width, plot.height);
    let max = 1;
    for (const s of series.values()) for (let i = 0; i < s.count; i++) max = Math.max(max, s.values[i]);
    g.strokeStyle = '#8a96a3';
    g.strokeRect(40, 10, plot.width - 50, plot.height - 30);
    g.fillStyle = '#1d2530';
    g.font = '11px system-ui';
    g.fillText(max.toFixed(0), 4, 16);
    g.fillText('0', 28, plot.height - 20);
    g.fillText(`last ${HISTORY} frames`, plot.width - 110, plot.height - 6);
    for (const s of series.values()) {
      g.strokeStyle = s.colour;
      g.lineWidth = 1.6;
      g.beginPath();
      for (let k = 0; k < s.count; k++) {
        const v = s.values[(s.next - s.count + k + HISTORY) % HISTORY];
        const x = 40 + ((plot.width - 50) * k) / (HISTORY - 1);
        const y = 10 + (plot.height - 30) * (1 - v / max);
        if (k) g.lineTo(x, y);
        else g.moveTo(x, y);
      }
      g.stroke();
    }
    legend.replaceChildren(...[...series].map(([d, s]) => h('span', {}, h('i', { style: `background:${s.colour}` }), d)));
  }

  function overlay(g, servo) {
    servo.constraints.forEach((c, k) => {
      const colour = COLOURS[k % COLOURS.length];
      g.strokeStyle = colour;
      g.fillStyle = colour;
      g.lineWidth = 2;
      for (const [pts, dash] of [[c.first, []], [c.second, [6, 4]]]) {
        g.setLineDash(dash);
        if (pts.length >= 2) {
          g.beginPath(); // a line feature: through its two points
          g.moveTo(pts[0][0], pts[0][1]);
          g.lineTo(pts[1][0], pts[1][1]);
          g.stroke();
        }
        for (const [u, v] of pts) {
          g.beginPath();
          g.arc(u, v, 4, 0, 2 * Math.PI);
          g.fill();
        }
      }
      if (c.first.length && c.second.length) {
        g.setLineDash([2, 3]); // the error: from the tool's feature to the target's
        g.beginPath();
        g.moveTo(c.first[0][0], c.first[0][1]);
        g.lineTo(c.second[0][0], c.second[0][1]);
        g.stroke();
      }
      g.setLineDash([]);
      g.font = '13px system-ui';
      g.fillText(`${c.description}  |e| = ${norm(c.error)}`, 8, 18 + 16 * k);
    });
  }

  async function step() {
    const servoReply = await fetch('/robot/servo', { cache: 'no-store' });
    const servo = servoReply.ok ? await servoReply.json() : null;
    // A frame exists once the robot's world has run (before, the route answers 404).
    const image = servo && servo.time > 0 ? await fetch('/robot/camera.jpg', { cache: 'no-store' }) : null;
    if (image?.ok) {
      const bitmap = await createImageBitmap(await image.blob());
      if (frame.width !== bitmap.width || frame.height !== bitmap.height) {
        frame.width = bitmap.width;
        frame.height = bitmap.height;
      }
      const g = frame.getContext('2d');
      g.drawImage(bitmap, 0, 0);
      bitmap.close();
      if (servo?.active) overlay(g, servo);
      frames++;
    }
    if (servo?.active) {
      record(servo.constraints);
      drawPlot();
    }
    const measured = servo?.active && servo.constraints.some((c) => c.error.length);
    caption.textContent = servo
      ? `frame ${frames} · ${servo.active ? `servoing (${servo.phase}), |e| = ${measured ? `${servo.errorNorm.toFixed(1)} px` : '– (features not measured yet)'}, rank ${servo.rank}` : 'not servoing'} · t = ${servo.time.toFixed(2)} s`
      : 'no robot on this rkgd';
    return servoReply.ok;
  }

  async function loop() {
    while (running) {
      const t0 = performance.now();
      let ok = false;
      try {
        ok = await step();
      } catch {
        ok = false;
      }
      if (!ok) {
        running = false;
        break;
      }
      await new Promise((r) => setTimeout(r, Math.max(0, period - (performance.now() - t0))));
    }
  }

  return {
    el,
    start() {
      if (running) return;
      running = true;
      loop();
    },
    stop() {
      running = false;
    },
    once: () => step().catch(() => false),
  };
}
