// A small 3D renderer on a 2D canvas: orbit camera, perspective projection, depth-sorted
// drones, goals, trails, safety spheres and the geofence box. World frame: X forward,
// Y left, Z up (as the server). No WebGL needed, so it also runs in headless browsers.

const TRAIL = 24; // positions kept per drone (every other stream frame: about 2.4 s)
const HUES = 12; // colour groups of drones
const BACKGROUND = "#0f141a";

export class View3D {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d", { alpha: false }); // opaque: cheaper to composite
    this.resolution = 1; // backing-store scale, lowered by the page when frames get slow
    this.fence = { lower: [-10, -10, 0.2], upper: [10, 10, 5] };
    this.rMin = 0.8;
    this.positions = []; this.goals = []; this.trails = [];
    this.ghosts = null; // a show's planned formation at the scrubbed time, (N, 3)
    this.ahead = null; // each drone's planned path over the next seconds, (N, K, 3)
    this.show = { goals: true, trails: true, radius: false, ahead: true };
    this.resetCamera();
    this.bindMouse();
  }

  resetCamera() { this.cam = { yaw: -2.4, pitch: 0.5, dist: 20, target: [0, 0, 1.5] }; }

  setSwarm(positions) {
    if (positions.length !== this.trails.length) this.trails = positions.map(() => []);
    this.updates = (this.updates || 0) + 1;
    if (this.updates % 2 === 0) {
      positions.forEach((p, i) => {
        const trail = this.trails[i];
        trail.push(p);
        if (trail.length > TRAIL) trail.shift();
      });
    }
    this.positions = positions;
  }

  bindMouse() {
    let last = null;
    const c = this.canvas;
    c.addEventListener("mousedown", (e) => { last = [e.clientX, e.clientY]; });
    window.addEventListener("mouseup", () => { last = null; });
    window.addEventListener("mousemove", (e) => {
      if (!last) return;
      this.cam.yaw -= (e.clientX - last[0]) * 0.008;
      this.cam.pitch = Math.min(1.5, Math.max(-0.2, this.cam.pitch + (e.clientY - last[1]) * 0.008));
      last = [e.clientX, e.clientY];
    });
    c.addEventListener("wheel", (e) => {
      e.preventDefault();
      this.cam.dist = Math.min(80, Math.max(3, this.cam.dist * Math.exp(e.deltaY * 0.001)));
    }, { passive: false });
    c.addEventListener("dblclick", () => this.resetCamera());
  }

  // Camera basis for the current orbit: eye position, right, up and forward unit vectors.
  basis() {
    const { yaw, pitch, dist, target } = this.cam;
    const eye = [target[0] + dist * Math.cos(pitch) * Math.cos(yaw),
      target[1] + dist * Math.cos(pitch) * Math.sin(yaw), target[2] + dist * Math.sin(pitch)];
    const f = norm(sub(target, eye));
    const r = norm(cross(f, [0, 0, 1]));
    return { eye, f, r, u: cross(r, f) };
  }

  // World point -> [screen x, screen y, depth] (depth <= 0: behind the camera).
  project(p, b) {
    const d = sub(p, b.eye);
    const z = dot(d, b.f);
    if (z <= 0.1) return [0, 0, -1];
    return [this.cx + (this.focal * dot(d, b.r)) / z, this.cy - (this.focal * dot(d, b.u)) / z, z];
  }

  draw() {
    const { canvas, ctx } = this;
    const w = canvas.clientWidth, h = canvas.clientHeight;
    const k = (window.devicePixelRatio || 1) * this.resolution;
    if (canvas.width !== Math.round(w * k) || canvas.height !== Math.round(h * k)) {
      canvas.width = Math.round(w * k); canvas.height = Math.round(h * k);
    }
    ctx.setTransform(k, 0, 0, k, 0, 0);
    ctx.fillStyle = BACKGROUND; ctx.fillRect(0, 0, w, h);
    this.cx = w / 2; this.cy = h / 2; this.focal = h / (2 * Math.tan(0.5));
    const b = this.basis();
    this.drawGround(b);
    if (this.show.trails) this.drawTrails(b);
    if (this.show.goals) this.drawGoals(b);
    if (this.show.ahead && this.ahead) this.drawAhead(b);
    if (this.ghosts) this.drawGhosts(b);
    this.drawDrones(b);
  }

  line(points, b, style, width = 1) {
    const ctx = this.ctx;
    ctx.strokeStyle = style; ctx.lineWidth = width; ctx.beginPath();
    for (let i = 0; i + 1 < points.length; i += 2) {
      const a = this.project(points[i], b), c = this.project(points[i + 1], b);
      if (a[2] > 0 && c[2] > 0) { ctx.moveTo(a[0], a[1]); ctx.lineTo(c[0], c[1]); }
    }
    ctx.stroke();
  }

  drawGround(b) {
    const [x0, y0, z0] = this.fence.lower, [x1, y1, z1] = this.fence.upper;
    const grid = [];
    for (let x = Math.ceil(x0); x <= x1; x += 2) grid.push([x, y0, 0], [x, y1, 0]);
    for (let y = Math.ceil(y0); y <= y1; y += 2) grid.push([x0, y, 0], [x1, y, 0]);
    this.line(grid, b, "#1d2833");
    this.line([[0, 0, 0], [2, 0, 0]], b, "#e06c75", 2); // X forward
    this.line([[0, 0, 0], [0, 2, 0]], b, "#98c379", 2); // Y left
    const box = [];
    for (const z of [z0, z1]) {
      box.push([x0, y0, z], [x1, y0, z], [x1, y0, z], [x1, y1, z], [x1, y1, z], [x0, y1, z], [x0, y1, z], [x0, y0, z]);
    }
    for (const [x, y] of [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]) box.push([x, y, z0], [x, y, z1]);
    this.line(box, b, "#3b5068");
  }

  drawTrails(b) {
    const ctx = this.ctx;
    ctx.strokeStyle = "#2f5870"; ctx.lineWidth = 1; ctx.beginPath(); // opaque: no blending
    for (const trail of this.trails) {
      let started = false;
      for (const p of trail) {
        const s = this.project(p, b);
        if (s[2] <= 0) { started = false; continue; }
        if (started) ctx.lineTo(s[0], s[1]); else ctx.moveTo(s[0], s[1]);
        started = true;
      }
    }
    ctx.stroke();
  }

  // The path each drone is planned to fly next (a moving formation, a show): from where
  // it is through its reference points, so a spin shows as arcs turning one way.
  drawAhead(b) {
    const ctx = this.ctx;
    ctx.strokeStyle = "#c678dd"; ctx.lineWidth = 1.5; ctx.beginPath();
    this.ahead.forEach((path, i) => {
      const start = this.positions[i];
      let prev = start ? this.project(start, b) : [0, 0, -1];
      for (const p of path) {
        const s = this.project(p, b);
        if (prev[2] > 0 && s[2] > 0) { ctx.moveTo(prev[0], prev[1]); ctx.lineTo(s[0], s[1]); }
        prev = s;
      }
    });
    ctx.stroke();
  }

  // A show's formation at the scrubbed time: hollow rings where the drones will be.
  drawGhosts(b) {
    const ctx = this.ctx;
    ctx.strokeStyle = "#e5c07b"; ctx.lineWidth = 1.5; ctx.beginPath();
    for (const g of this.ghosts) {
      const s = this.project(g, b);
      if (s[2] <= 0) continue;
      const r = Math.max(3, (0.14 * this.focal) / s[2]);
      ctx.moveTo(s[0] + r, s[1]); ctx.arc(s[0], s[1], r, 0, 2 * Math.PI);
    }
    ctx.stroke();
  }

  drawGoals(b) {
    const ctx = this.ctx;
    ctx.strokeStyle = "#ffd166"; ctx.lineWidth = 1; ctx.beginPath();
    for (const g of this.goals) {
      const s = this.project(g, b);
      if (s[2] <= 0) continue;
      const r = Math.max(2, (0.1 * this.focal) / s[2]);
      ctx.moveTo(s[0] - r, s[1]); ctx.lineTo(s[0] + r, s[1]);
      ctx.moveTo(s[0], s[1] - r); ctx.lineTo(s[0], s[1] + r);
    }
    ctx.stroke();
  }

  // Drones as discs sized by depth, in HUES colour groups (one fill per group keeps the
  // canvas fast at hundreds of drones); the safety sphere (radius r_min / 2: two spheres
  // overlap exactly when drones are closer than r_min) on demand.
  drawDrones(b) {
    const ctx = this.ctx, n = this.positions.length;
    const groups = Array.from({ length: HUES }, () => []);
    this.positions.forEach((p, i) => {
      const s = this.project(p, b);
      if (s[2] > 0) groups[Math.floor((i * HUES) / Math.max(n, 1))].push(s);
    });
    groups.forEach((group, k) => {
      ctx.fillStyle = `hsl(${(360 * k) / HUES}, 70%, 60%)`;
      ctx.beginPath();
      for (const [x, y, z] of group) {
        const r = Math.max(2.5, (0.12 * this.focal) / z);
        ctx.moveTo(x + r, y); ctx.arc(x, y, r, 0, 2 * Math.PI);
      }
      ctx.fill();
    });
    if (!this.show.radius) return;
    ctx.strokeStyle = "rgba(255, 123, 114, 0.45)"; ctx.lineWidth = 1; ctx.beginPath();
    for (const group of groups) {
      for (const [x, y, z] of group) {
        const r = (0.5 * this.rMin * this.focal) / z;
        ctx.moveTo(x + r, y); ctx.arc(x, y, r, 0, 2 * Math.PI);
      }
    }
    ctx.stroke();
  }
}

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => { const l = Math.hypot(...a) || 1; return [a[0] / l, a[1] / l, a[2] / l]; };
