// The 3D viewer of animation.html: reads the run's scene (inlined JSON, written by
// crates/cli/src/animation) and draws it with three.js. World frame: z up, x and y on the ground,
// as in docs/model.md; the platform frame's origin is at z = 0.
//
// Everything the scene shows at a sample comes from the data of that sample: Rust computes the
// geometry (platform pose, wheel angles, the arm's link frames, the tool point in the platform
// frame; a URDF arm's visuals, its meshes read and embedded as base64 arrays); the viewer only
// places it, so `endEffector()` (read back from the scene graph) checks
// the placement against the run's x_ee, y_ee, z_ee.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);

const data = JSON.parse(document.getElementById('mobman-data').textContent);
const n = data.t.length;
const duration = n > 0 ? data.t[n - 1] - data.t[0] : 0;
const t0 = n > 0 ? data.t[0] : 0;
const links = data.arm.links;

// ---- renderer, cameras, controls
const view = document.getElementById('view');
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
} catch (err) {
  document.getElementById('overlay').textContent = 'WebGL is not available: ' + err.message;
  throw err;
}
renderer.setPixelRatio(window.devicePixelRatio || 1);
view.appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f5f7);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(-4, -6, 10);
scene.add(sun);

// Extent of everything drawn on the ground, for the grid and the top view.
const extent = (() => {
  const xs = data.platform_path.x.concat(data.desired.x);
  const ys = data.platform_path.y.concat(data.desired.y);
  // A loop, not Math.min(...v): spreading a long array into a call overflows the stack.
  const range = (v) => {
    let lo = Infinity, hi = -Infinity;
    for (const a of v) {
      if (Number.isFinite(a)) {
        lo = Math.min(lo, a);
        hi = Math.max(hi, a);
      }
    }
    return lo <= hi ? [lo, hi] : [0, 0];
  };
  const [x0, x1] = range(xs), [y0, y1] = range(ys);
  return { x0: x0 - 2, x1: x1 + 2, y0: y0 - 2, y1: y1 + 2 };
})();
const centre = new THREE.Vector3((extent.x0 + extent.x1) / 2, (extent.y0 + extent.y1) / 2, 0);
const span = Math.max(extent.x1 - extent.x0, extent.y1 - extent.y0, 4);

const perspective = new THREE.PerspectiveCamera(45, 1, 0.05, 10 * span + 100);
perspective.position.set(centre.x - 0.3 * span, centre.y - 0.9 * span, 0.6 * span);
const orbit = new OrbitControls(perspective, renderer.domElement);
orbit.target.copy(centre);
orbit.update();

const top = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.1, 1000);
top.up.set(0, 1, 0);
top.position.set(centre.x, centre.y, 200);
top.lookAt(centre.x, centre.y, 0);
const topControls = new OrbitControls(top, renderer.domElement);
topControls.enableRotate = false;
topControls.target.set(centre.x, centre.y, 0);
topControls.screenSpacePanning = true;
topControls.enabled = false;
topControls.update();

// ---- the ground: a grid of 1 m cells over the paths' extent and 10 m beyond, so that the
// follow camera sees ground behind the robot too. Each cell's side is its own segment: some
// software rasterizers (SwiftShader) drop a whole line that passes behind the camera.
{
  const cells = Math.ceil(span / 2) * 2 + 20;
  const x0 = Math.round(centre.x) - cells / 2, y0 = Math.round(centre.y) - cells / 2;
  const minor = [], major = [];
  for (let k = 0; k <= cells; k++) {
    const into = (k + x0) % 5 === 0 ? major : minor;
    const intoY = (k + y0) % 5 === 0 ? major : minor;
    for (let j = 0; j < cells; j++) {
      into.push(x0 + k, y0 + j, 0, x0 + k, y0 + j + 1, 0);
      intoY.push(x0 + j, y0 + k, 0, x0 + j + 1, y0 + k, 0);
    }
  }
  for (const [points, color] of [[minor, 0xd0d4da], [major, 0xa9afb8]]) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
    scene.add(new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color })));
  }
  const axes = new THREE.AxesHelper(1);
  axes.position.z = 0.001;
  scene.add(axes);
}

// ---- paths: desired (whole), travelled and tool trails (up to the current sample)
function line(xs, ys, zs, color, z) {
  const points = new Float32Array(3 * xs.length);
  for (let i = 0; i < xs.length; i++) {
    points[3 * i] = xs[i];
    points[3 * i + 1] = ys[i];
    points[3 * i + 2] = zs ? zs[i] : z;
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(points, 3));
  const l = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color }));
  l.frustumCulled = false;
  scene.add(l);
  return l;
}
line(data.desired.x, data.desired.y, null, 0x2c7be5, 0.003);
const trail = line(data.platform_path.x, data.platform_path.y, null, 0xe8590c, 0.006);
const toolTrail = line(data.tool_path.x, data.tool_path.y, data.tool_path.z, 0x2f9e44, 0);

// ---- the platform: a box with four wheels turning by φ1 (left) and φ2 (right)
const p = data.platform;
const wheelWidth = Math.min(0.6 * p.wheel_radius, 0.5 * p.half_width);
const bodyLength = p.front_axle_distance + p.rear_axle_distance + p.wheel_radius;
const bodyWidth = Math.max(2 * p.half_width - 1.2 * wheelWidth, 0.05);
const bodyHeight = p.wheel_radius;
const bodyX = (p.front_axle_distance - p.rear_axle_distance) / 2;
const bodyZ = 1.2 * p.wheel_radius;

function platformBody(material) {
  const body = new THREE.Mesh(new THREE.BoxGeometry(bodyLength, bodyWidth, bodyHeight), material);
  body.position.set(bodyX, 0, bodyZ);
  return body;
}

const platform = new THREE.Group();
scene.add(platform);
platform.add(platformBody(new THREE.MeshStandardMaterial({ color: 0x5c6670, roughness: 0.7 })));
{
  // The front, so that the heading can be read.
  const nose = new THREE.Mesh(
    new THREE.ConeGeometry(0.3 * bodyWidth, 0.25 * bodyLength, 16),
    new THREE.MeshStandardMaterial({ color: 0xfab005 }),
  );
  nose.rotation.z = -Math.PI / 2;
  nose.position.set(bodyX + 0.5 * bodyLength - 0.125 * bodyLength, 0, bodyZ + 0.5 * bodyHeight + 0.01);
  nose.scale.set(1, 1, 0.2);
  platform.add(nose);
}
const wheels = { left: [], right: [] };
{
  const tyre = new THREE.MeshStandardMaterial({ color: 0x222428, roughness: 0.9 });
  const spokeMaterial = new THREE.MeshStandardMaterial({ color: 0xdee2e6 });
  for (const [side, y] of [['left', p.half_width], ['right', -p.half_width]]) {
    for (const x of [p.front_axle_distance, -p.rear_axle_distance]) {
      const wheel = new THREE.Group();
      wheel.position.set(x, y, p.wheel_radius);
      // CylinderGeometry's axis is y: the axle.
      wheel.add(new THREE.Mesh(new THREE.CylinderGeometry(p.wheel_radius, p.wheel_radius, wheelWidth, 24), tyre));
      const spoke = new THREE.Mesh(
        new THREE.BoxGeometry(1.8 * p.wheel_radius, 1.02 * wheelWidth, 0.2 * p.wheel_radius),
        spokeMaterial,
      );
      wheel.add(spoke);
      platform.add(wheel);
      wheels[side].push(wheel);
    }
  }
}

// The desired pose as a ghost.
const ghost = new THREE.Group();
ghost.add(
  platformBody(new THREE.MeshBasicMaterial({ color: 0x2c7be5, transparent: true, opacity: 0.25, depthWrite: false })),
);
scene.add(ghost);

// ---- the arm: link frames in the platform frame, cylinders between consecutive frame origins
// (and from the last to the tool point), and each link's primitive visuals in its own frame.
const frames = [];
for (let k = 0; k < links; k++) {
  const frame = new THREE.Group();
  platform.add(frame);
  frames.push(frame);
}
const armMaterial = new THREE.MeshStandardMaterial({ color: 0xc92a2a, roughness: 0.5, metalness: 0.1 });
const jointMaterial = new THREE.MeshStandardMaterial({ color: 0x343a40 });
const radius = data.arm.radius;
const rods = [];
const joints = [];
for (let k = 0; k < links; k++) {
  // Unit-height cylinder along y, scaled to the segment's length each frame.
  const rod = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, 1, 16), armMaterial);
  platform.add(rod);
  rods.push(rod);
  const joint = new THREE.Mesh(new THREE.SphereGeometry(1.4 * radius, 16, 12), jointMaterial);
  frames[k].add(joint);
  joints.push(joint);
}
const visualMaterial = new THREE.MeshStandardMaterial({ color: 0x868e96, roughness: 0.6 });
// A primitive shape's geometry (URDF's conventions: cylinders and capsules along z), or null.
function primitive(v) {
  let geometry = null;
  if (v.shape === 'box') {
    geometry = new THREE.BoxGeometry(v.size[0], v.size[1], v.size[2]);
  } else if (v.shape === 'cylinder') {
    // URDF cylinders run along z; three's along y.
    geometry = new THREE.CylinderGeometry(v.radius, v.radius, v.length, 24);
    geometry.rotateX(Math.PI / 2);
  } else if (v.shape === 'capsule') {
    geometry = new THREE.CapsuleGeometry(v.radius, v.length, 8, 24);
    geometry.rotateX(Math.PI / 2);
  } else if (v.shape === 'sphere') {
    geometry = new THREE.SphereGeometry(v.radius, 24, 16);
  } else {
    console.warn('unknown visual shape ' + v.shape);
  }
  return geometry;
}
for (const v of data.arm.visuals) {
  const geometry = primitive(v);
  if (!geometry) continue;
  const mesh = new THREE.Mesh(geometry, visualMaterial);
  mesh.position.fromArray(v.origin.xyz);
  mesh.quaternion.fromArray(v.origin.quat);
  frames[v.link].add(mesh);
}
// A URDF arm's visuals (data.visuals, absent for the 5R): shapes and embedded meshes drawn
// instead of the rods and joints of their links.
const drawnLinks = new Set();
if (data.visuals) {
  const bytes = (b64) => {
    const text = atob(b64);
    const out = new Uint8Array(text.length);
    for (let k = 0; k < text.length; k++) out[k] = text.charCodeAt(k);
    return out.buffer;
  };
  const geometries = data.visuals.meshes.map((m) => {
    const geometry = new THREE.BufferGeometry();
    // Positions come as int16 in the box around the mesh: centre + half * v / 32767.
    const quantized = new Int16Array(bytes(m.positions));
    const positions = new Float32Array(quantized.length);
    for (let k = 0; k < quantized.length; k++) positions[k] = m.centre[k % 3] + (m.half * quantized[k]) / 32767;
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geometry.setAttribute('normal', new THREE.BufferAttribute(new Int8Array(bytes(m.normals)), 3, true));
    const indices = m.wide ? new Uint32Array(bytes(m.indices)) : new Uint16Array(bytes(m.indices));
    geometry.setIndex(new THREE.BufferAttribute(indices, 1));
    m.groups.forEach(([start, count], k) => geometry.addGroup(3 * start, 3 * count, k));
    geometry.computeBoundingSphere();
    return geometry;
  });
  const material = (rgba) => {
    if (!rgba) return visualMaterial;
    const [r, g, b, a] = rgba;
    return new THREE.MeshStandardMaterial({
      color: new THREE.Color().setRGB(r, g, b, THREE.SRGBColorSpace),
      roughness: 0.6,
      transparent: a < 1,
      opacity: a,
      // Meshes from CAD files do not always wind their faces outwards.
      side: THREE.DoubleSide,
    });
  };
  for (const v of data.visuals.parts) {
    let mesh;
    if (v.shape === 'mesh') {
      const groups = data.visuals.meshes[v.mesh].groups;
      mesh = new THREE.Mesh(geometries[v.mesh], groups.map((g) => material(g[2] || v.color)));
      mesh.scale.fromArray(v.scale);
    } else {
      const geometry = primitive(v);
      if (!geometry) continue;
      mesh = new THREE.Mesh(geometry, material(v.color));
    }
    mesh.position.fromArray(v.origin.xyz);
    mesh.quaternion.fromArray(v.origin.quat);
    frames[v.link].add(mesh);
    drawnLinks.add(v.link);
  }
  // The last frame is the tip's, on the last body: its joint ball would hang off the tool.
  for (const k of [...drawnLinks, links - 1]) joints[k].visible = false;
}
const tool = new THREE.Mesh(
  new THREE.SphereGeometry(1.6 * radius, 16, 12),
  new THREE.MeshStandardMaterial({ color: 0x2f9e44 }),
);
platform.add(tool);
// With visuals the robot's own geometry shows its tool; the marker would hide it.
tool.visible = !data.visuals;

// ---- the state at a sample
let index = 0;
const yAxis = new THREE.Vector3(0, 1, 0);
const from = new THREE.Vector3(), to = new THREE.Vector3(), d = new THREE.Vector3();

function show(i) {
  index = i;
  const s = data.platform_path;
  platform.position.set(s.x[i], s.y[i], 0);
  platform.rotation.set(0, 0, s.theta[i]);
  for (const w of wheels.left) w.rotation.y = data.wheels.phi1[i];
  for (const w of wheels.right) w.rotation.y = data.wheels.phi2[i];
  ghost.position.set(data.desired.x[i], data.desired.y[i], 0);
  ghost.rotation.set(0, 0, data.desired.theta[i]);
  const f = data.arm.frames;
  for (let k = 0; k < links; k++) {
    const o = 7 * (i * links + k);
    frames[k].position.set(f[o], f[o + 1], f[o + 2]);
    frames[k].quaternion.set(f[o + 3], f[o + 4], f[o + 5], f[o + 6]);
  }
  tool.position.set(data.arm.tool.x[i], data.arm.tool.y[i], data.arm.tool.z[i]);
  for (let k = 0; k < links; k++) {
    from.copy(frames[k].position);
    to.copy(k + 1 < links ? frames[k + 1].position : tool.position);
    d.subVectors(to, from);
    const length = d.length();
    // Frames are rounded to 1e-6 and the tool point is not: a rod shorter than 1e-5 m joins
    // two places that are one (the tip frame and the tool point) and would be a flat disc.
    rods[k].visible = length > 1e-5 && !drawnLinks.has(k);
    if (rods[k].visible) {
      rods[k].position.addVectors(from, to).multiplyScalar(0.5);
      rods[k].quaternion.setFromUnitVectors(yAxis, d.divideScalar(length));
      rods[k].scale.set(1, length, 1);
    }
  }
  trail.geometry.setDrawRange(0, i + 1);
  toolTrail.geometry.setDrawRange(0, i + 1);
  const o = data.overlay;
  const fmt = (v, digits) => (Number.isFinite(v) ? v.toFixed(digits) : '–');
  // |e_q| decays exponentially: its magnitude is what is read.
  const exp = (v) => (Number.isFinite(v) ? v.toExponential(2) : '–');
  overlay.textContent =
    `${data.name}   t = ${fmt(data.t[i], 2)} s of ${fmt(data.t[n - 1], 2)} s\n` +
    `position error  ${fmt(o.position_error[i], 4)} m\n` +
    `heading error   ${fmt(o.heading_error[i], 4)} rad\n` +
    `|e_q|           ${exp(o.joint_error[i])} rad\n` +
    `u1 / u2         ${fmt(o.u1[i], 2)} / ${fmt(o.u2[i], 2)} N·m`;
  slider.value = String(i);
}

// The sample shown at time t (seconds from the first sample's time, as the slider): the last
// sample at or before t.
function sampleAt(t) {
  const target = t0 + t;
  let lo = 0, hi = n - 1;
  if (!(target > data.t[0])) return 0;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (data.t[mid] <= target) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

// ---- controls
const overlay = document.getElementById('overlay');
const slider = document.getElementById('time');
const playButton = document.getElementById('play');
const speedSelect = document.getElementById('speed');
const cameraSelect = document.getElementById('camera');
slider.max = String(Math.max(n - 1, 0));

let playing = !location.hash.includes('paused');
let time = 0; // seconds since the first sample
function setPlaying(on) {
  playing = on && n > 1;
  playButton.textContent = playing ? '❚❚ pause' : '▶ play';
}
playButton.addEventListener('click', () => {
  if (!playing && time >= duration) time = 0;
  setPlaying(!playing);
});
slider.addEventListener('input', () => {
  const i = Number(slider.value);
  time = data.t[i] - t0;
  show(i);
  draw();
});
cameraSelect.addEventListener('change', () => {
  orbit.enabled = cameraSelect.value !== 'top';
  topControls.enabled = cameraSelect.value === 'top';
  draw();
});
document.addEventListener('keydown', (e) => {
  if (e.key === ' ' && e.target === document.body) {
    e.preventDefault();
    playButton.click();
  }
});

// Marks on the slider: the corners of the desired path and other events, from the data.
{
  const marks = document.getElementById('marks');
  for (const m of data.marks) {
    const tick = document.createElement('span');
    tick.className = 'mark';
    tick.style.left = (duration > 0 ? (100 * (m.t - t0)) / duration : 0) + '%';
    tick.title = `${m.label} at t = ${m.t} s`;
    tick.addEventListener('click', () => {
      time = m.t - t0;
      show(sampleAt(time));
      draw();
    });
    marks.appendChild(tick);
  }
}

// ---- drawing
const followOffset = new THREE.Vector3();
let lastTarget = null;
function resize() {
  const w = view.clientWidth || 800, h = view.clientHeight || 600;
  renderer.setSize(w, h, false);
  perspective.aspect = w / h;
  perspective.updateProjectionMatrix();
  const half = 0.55 * span;
  const a = w / h;
  top.left = -half * Math.max(a, 1);
  top.right = half * Math.max(a, 1);
  top.top = half / Math.min(a, 1);
  top.bottom = -half / Math.min(a, 1);
  top.updateProjectionMatrix();
}
function draw() {
  const mode = cameraSelect.value;
  if (mode === 'follow') {
    // The camera keeps its offset from the robot; the user may still orbit around it.
    const target = new THREE.Vector3(platform.position.x, platform.position.y, 0.5);
    if (lastTarget) {
      followOffset.subVectors(target, lastTarget);
      perspective.position.add(followOffset);
    } else {
      perspective.position.set(target.x - 4, target.y - 5, 3.5);
    }
    orbit.target.copy(target);
    orbit.update();
    lastTarget = target;
  } else {
    lastTarget = null;
  }
  renderer.render(scene, mode === 'top' ? top : perspective);
}
// The loop below draws every frame, so the controls need no listeners of their own.
window.addEventListener('resize', resize);

let ready = false;
let before = null;
function frame(now) {
  if (playing && before !== null) {
    time += ((now - before) / 1000) * Number(speedSelect.value);
    if (time >= duration) {
      time = duration;
      setPlaying(false);
    }
    show(sampleAt(time));
  }
  before = now;
  draw();
  ready = true;
  requestAnimationFrame(frame);
}

resize();
show(0);
setPlaying(playing);
requestAnimationFrame(frame);

window.mobman = {
  /** True once the first frame is drawn. */
  get ready() {
    return ready;
  },
  /** The run's duration [s], from the first sample to the last. */
  duration,
  /** Shows the last sample at or before `t` seconds (from the first sample); resolves when drawn. */
  seek(t) {
    time = Math.min(Math.max(Number(t), 0), duration);
    show(sampleAt(time));
    draw();
    return Promise.resolve();
  },
  /** The tool point [x, y, z] in the world frame, read back from the scene graph. */
  endEffector() {
    tool.updateWorldMatrix(true, false);
    const w = new THREE.Vector3().setFromMatrixPosition(tool.matrixWorld);
    return [w.x, w.y, w.z];
  },
  /** The platform's pose [x, y, θ] in the world frame, from the scene graph. */
  platformPose() {
    return [platform.position.x, platform.position.y, platform.rotation.z];
  },
  /** Where the world point [x, y, z] is drawn: [x, y] in CSS pixels from the page's top left. */
  project(point) {
    const camera = cameraSelect.value === 'top' ? top : perspective;
    camera.updateMatrixWorld();
    const ndc = new THREE.Vector3().fromArray(point).project(camera);
    const box = renderer.domElement.getBoundingClientRect();
    return [box.left + ((ndc.x + 1) / 2) * box.width, box.top + ((1 - ndc.y) / 2) * box.height];
  },
};
