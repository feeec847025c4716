// The walk viewer of `biped-cosim view`: builds the robots from their URDF text (links with box / cylinder /
// sphere visuals, fixed and revolute joints), animates them with the computed joint trajectories and draws the
// ZMP and the support polygon on the ground. Everything it shows comes from the JSON in <script id="walk-data">
// (written by src/io/view.rs). Bundled with three.js by scripts/build_view.sh into assets/view/viewer.min.js.
import {
  AmbientLight,
  BoxGeometry,
  BufferGeometry,
  Color,
  CylinderGeometry,
  DirectionalLight,
  DoubleSide,
  Euler,
  Float32BufferAttribute,
  GridHelper,
  Group,
  Line,
  LineBasicMaterial,
  LineDashedMaterial,
  LineLoop,
  Matrix4,
  Mesh,
  MeshBasicMaterial,
  MeshLambertMaterial,
  PerspectiveCamera,
  PlaneGeometry,
  Quaternion,
  Scene,
  Shape,
  ShapeGeometry,
  SphereGeometry,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const nums = (s, n, fill = 0) => {
  const v = (s || '').trim().split(/\s+/).filter((x) => x.length).map(Number);
  while (v.length < n) v.push(fill);
  return v;
};

// A URDF <origin> as a matrix (xyz, then rpy = Rz(yaw) Ry(pitch) Rx(roll)).
function originMatrix(el) {
  const xyz = nums(el && el.getAttribute('xyz'), 3);
  const rpy = nums(el && el.getAttribute('rpy'), 3);
  const q = new Quaternion().setFromEuler(new Euler(rpy[0], rpy[1], rpy[2], 'ZYX'));
  return new Matrix4().compose(new Vector3(...xyz), q, new Vector3(1, 1, 1));
}

function child(el, tag) {
  for (const c of el.children) if (c.tagName === tag) return c;
  return null;
}

// Geometry of a <visual>: box (size x y z), cylinder (radius, length along z), sphere (radius).
function visualMesh(v, materials) {
  const g = child(v, 'geometry');
  if (!g) return null;
  let geom = null;
  const box = child(g, 'box');
  const cyl = child(g, 'cylinder');
  const sph = child(g, 'sphere');
  if (box) geom = new BoxGeometry(...nums(box.getAttribute('size'), 3, 0.01));
  else if (cyl) {
    const r = Number(cyl.getAttribute('radius'));
    geom = new CylinderGeometry(r, r, Number(cyl.getAttribute('length')), 20);
    geom.rotateX(Math.PI / 2); // three's cylinder runs along y, URDF's along z
  } else if (sph) geom = new SphereGeometry(Number(sph.getAttribute('radius')), 20, 14);
  if (!geom) return null;
  const m = child(v, 'material');
  let color = new Color(0.7, 0.7, 0.72);
  if (m) {
    const c = child(m, 'color');
    if (c) color = new Color(...nums(c.getAttribute('rgba'), 3));
    else if (materials[m.getAttribute('name')]) color = materials[m.getAttribute('name')];
  }
  const mesh = new Mesh(geom, new MeshLambertMaterial({ color }));
  mesh.applyMatrix4(originMatrix(child(v, 'origin')));
  return mesh;
}

// A robot from URDF text: { root (Group of the root link), links: name -> Group, joints: name -> joint }.
export function buildUrdf(text) {
  const doc = new DOMParser().parseFromString(text, 'application/xml');
  const err = doc.querySelector('parsererror');
  if (err) throw new Error('URDF: ' + err.textContent);
  const robot = doc.documentElement;
  const materials = {};
  for (const m of robot.children) {
    if (m.tagName !== 'material') continue;
    const c = child(m, 'color');
    if (c) materials[m.getAttribute('name')] = new Color(...nums(c.getAttribute('rgba'), 3));
  }
  const links = {};
  for (const l of robot.children) {
    if (l.tagName !== 'link') continue;
    const g = new Group();
    g.name = l.getAttribute('name');
    for (const v of l.children) {
      if (v.tagName !== 'visual') continue;
      const mesh = visualMesh(v, materials);
      if (mesh) g.add(mesh);
    }
    links[g.name] = g;
  }
  const joints = {};
  const children = new Set();
  for (const j of robot.children) {
    if (j.tagName !== 'joint') continue;
    const parent = links[child(j, 'parent').getAttribute('link')];
    const linkName = child(j, 'child').getAttribute('link');
    const c = links[linkName];
    if (!parent || !c) throw new Error(`URDF joint ${j.getAttribute('name')}: unknown link`);
    // joint frame at the origin in the parent; the child link turns in it about the axis
    const frame = new Group();
    frame.applyMatrix4(originMatrix(child(j, 'origin')));
    parent.add(frame);
    frame.add(c);
    children.add(linkName);
    const axis = child(j, 'axis');
    joints[j.getAttribute('name')] = {
      type: j.getAttribute('type'),
      axis: new Vector3(...nums(axis && axis.getAttribute('xyz'), 3)).normalize(),
      link: c,
    };
  }
  const roots = Object.keys(links).filter((n) => !children.has(n));
  if (roots.length !== 1) throw new Error(`URDF: expected one root link, found ${roots.join(', ')}`);
  return { root: links[roots[0]], links, joints };
}

export function setJoint(joint, q) {
  if (joint.type === 'revolute' || joint.type === 'continuous') joint.link.quaternion.setFromAxisAngle(joint.axis, q);
}

function polyLine(points, z, material, closed) {
  const g = new BufferGeometry();
  const p = [];
  for (const [x, y] of points) p.push(x, y, z);
  g.setAttribute('position', new Float32BufferAttribute(p, 3));
  const l = closed ? new LineLoop(g, material) : new Line(g, material);
  if (material.isLineDashedMaterial) l.computeLineDistances();
  return l;
}

// Index and weight of time `t` between the frames `times` (uniform or not).
function locate(times, t) {
  const n = times.length;
  if (t <= times[0]) return [0, 0];
  if (t >= times[n - 1]) return [n - 1, 0];
  let lo = 0;
  let hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t) lo = mid;
    else hi = mid;
  }
  return [lo, (t - times[lo]) / (times[hi] - times[lo])];
}

const lerp = (a, b, w) => a + (b - a) * w;

export function start(data, el) {
  const times = data.t;
  const t0 = times[0];
  const t1 = times[times.length - 1];
  const renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(window.innerWidth, window.innerHeight);
  renderer.setClearColor(0xeef2f6);
  el.view.appendChild(renderer.domElement);
  const scene = new Scene();
  scene.add(new AmbientLight(0xffffff, 1.2));
  const sun = new DirectionalLight(0xffffff, 2.2);
  sun.position.set(2, -3, 5);
  scene.add(sun);
  // The inertial frame of the walk lies in the ground; on a slope it is turned so that +x walks uphill.
  const world = new Group();
  world.rotation.y = -(data.slope_rad || 0);
  scene.add(world);

  const ground = new Mesh(
    new PlaneGeometry(40, 40),
    new MeshLambertMaterial({ color: 0xd9dee4, side: DoubleSide }),
  );
  ground.position.z = -0.001;
  world.add(ground);
  const grid = new GridHelper(40, 200, 0x8f9aa6, 0xaab3bd);
  grid.rotation.x = Math.PI / 2;
  world.add(grid);

  for (const f of data.footprints || [])
    world.add(polyLine(f, 0.001, new LineBasicMaterial({ color: 0x8a96a3 }), true));
  const planned = new LineBasicMaterial({ color: 0x1f5fbf });
  const actual = new LineDashedMaterial({ color: 0xd0342c, dashSize: 0.02, gapSize: 0.012 });
  if (data.zmp_planned) world.add(polyLine(data.zmp_planned, 0.003, planned, false));
  if (data.zmp_actual) world.add(polyLine(data.zmp_actual, 0.004, actual, false));
  // the ZMP and the support polygon are drawn over the soles (they lie under a foot in contact)
  const marker = (color, r) => {
    const m = new Mesh(new SphereGeometry(r, 16, 10), new MeshBasicMaterial({ color, depthTest: false }));
    m.renderOrder = 3;
    world.add(m);
    return m;
  };
  const zp = data.zmp_planned && marker(0x1f5fbf, 0.014);
  const za = data.zmp_actual && marker(0xd0342c, 0.011);
  const support = new Group();
  world.add(support);
  support.renderOrder = 2;
  const supportFill = new MeshBasicMaterial({ color: 0x2e9e4f, transparent: true, opacity: 0.4, side: DoubleSide, depthWrite: false, depthTest: false });
  const supportEdge = new LineBasicMaterial({ color: 0x1d7a3a, depthTest: false });

  const robots = data.robots.map((r) => ({ spec: r, urdf: buildUrdf(r.urdf) }));
  const byName = {};
  for (const r of robots) byName[r.spec.name] = r;
  for (const r of robots) {
    const m = r.spec.mount;
    if (!m) {
      world.add(r.urdf.root);
      continue;
    }
    const parent = byName[m.robot] && byName[m.robot].urdf.links[m.link];
    if (!parent) throw new Error(`mount of ${r.spec.name}: no link ${m.robot}/${m.link}`);
    const g = new Group();
    g.position.set(...m.xyz);
    g.quaternion.set(...m.quat);
    if (m.mirror_y) g.scale.set(1, -1, 1);
    g.add(r.urdf.root);
    parent.add(g);
  }
  let payload = null;
  if (data.payload) {
    payload = new Mesh(new BoxGeometry(1, 1, 1), new MeshLambertMaterial({ color: 0xc98a2b }));
    world.add(payload);
  }

  const camera = new PerspectiveCamera(40, window.innerWidth / window.innerHeight, 0.05, 100);
  camera.up.set(0, 0, 1);
  const controls = new OrbitControls(camera, renderer.domElement);
  const base0 = robots[0].spec.base[0];
  // #view=side|front|top, else three-quarter from ahead on the right
  const views = { side: [0, -4.2, 0.9], front: [4.2, 0, 0.9], top: [0, -0.01, 5.5] };
  const viewHash = /(?:^#|&)view=(\w+)/.exec(window.location.hash);
  const eye = views[viewHash && viewHash[1]] || [2.4, -3.4, 1.7];
  world.updateMatrixWorld(true);
  const followed = world.localToWorld(new Vector3(base0[0], base0[1], 0));
  controls.target.set(followed.x, followed.y, followed.z + 0.8);
  camera.position.set(followed.x + eye[0], followed.y + eye[1], followed.z + eye[2]);
  controls.update();

  const tmp = new Vector3();
  const tmp2 = new Vector3();
  const qa = new Quaternion();
  const qb = new Quaternion();
  let lastSupport = -1;

  function pose(t) {
    const [k, w] = locate(times, t);
    const k1 = Math.min(k + 1, times.length - 1);
    for (const r of robots) {
      const s = r.spec;
      if (s.base) {
        const a = s.base[k];
        const b = s.base[k1];
        r.urdf.root.position.set(lerp(a[0], b[0], w), lerp(a[1], b[1], w), lerp(a[2], b[2], w));
        qa.set(a[3], a[4], a[5], a[6]);
        qb.set(b[3], b[4], b[5], b[6]);
        r.urdf.root.quaternion.slerpQuaternions(qa, qb, w);
      }
      s.joints.forEach((name, j) => {
        const joint = r.urdf.joints[name];
        if (joint) setJoint(joint, lerp(s.q[k][j], s.q[k1][j], w));
      });
    }
    const at = (path) => (path ? [lerp(path[k][0], path[k1][0], w), lerp(path[k][1], path[k1][1], w)] : null);
    const p = at(data.zmp_planned);
    if (p) zp.position.set(p[0], p[1], 0.006);
    const a = at(data.zmp_actual);
    if (a) za.position.set(a[0], a[1], 0.008);
    const ks = w < 0.5 ? k : k1;
    if (data.support && ks !== lastSupport) {
      lastSupport = ks;
      support.clear();
      const poly = data.support[ks];
      if (poly.length >= 3) {
        const shape = new Shape(poly.map(([x, y]) => ({ x, y })));
        const fill = new Mesh(new ShapeGeometry(shape), supportFill);
        fill.position.z = 0.002;
        fill.renderOrder = 2;
        support.add(fill);
      }
      if (poly.length >= 2) {
        const edge = polyLine(poly, 0.0025, supportEdge, poly.length >= 3);
        edge.renderOrder = 2;
        support.add(edge);
      }
    }
    scene.updateMatrixWorld(true);
    if (payload) {
      const [ra, la] = data.payload.between.map(([robot, link]) => byName[robot].urdf.links[link]);
      ra.getWorldPosition(tmp);
      la.getWorldPosition(tmp2);
      world.worldToLocal(tmp);
      world.worldToLocal(tmp2);
      const span = Math.max(tmp.distanceTo(tmp2), 0.05);
      const side = Math.sqrt(data.payload.kg / data.payload.density / span);
      payload.position.copy(tmp).add(tmp2).multiplyScalar(0.5);
      payload.scale.set(side, span, side);
      qa.setFromUnitVectors(new Vector3(0, 1, 0), tmp2.clone().sub(tmp).normalize());
      payload.quaternion.copy(qa);
    }
    // the camera follows the hip along the ground (up the slope too)
    const root = robots[0].urdf.root;
    tmp2.set(root.position.x, root.position.y, 0);
    world.localToWorld(tmp2);
    if (el.follow.checked) {
      tmp.copy(tmp2).sub(followed);
      camera.position.add(tmp);
      controls.target.add(tmp);
    }
    followed.copy(tmp2);
    el.time.textContent = `t = ${t.toFixed(3)} s`;
    el.slider.value = String(t);
  }

  const render = () => renderer.render(scene, camera);
  let t = t0;
  let playing = true;
  let last = null;
  const hash = /(?:^#|&)t=([-+0-9.eE]+)/.exec(window.location.hash);
  if (hash && Number.isFinite(Number(hash[1]))) {
    t = Math.min(Math.max(Number(hash[1]), t0), t1);
    playing = false;
  }
  el.slider.min = String(t0);
  el.slider.max = String(t1);
  el.slider.step = String(Math.max((t1 - t0) / 2000, 1e-4));
  const setButton = () => (el.play.textContent = playing ? 'Pause' : 'Play');
  setButton();
  el.play.addEventListener('click', () => {
    playing = !playing;
    if (playing && t >= t1) t = t0;
    last = null;
    setButton();
  });
  el.slider.addEventListener('input', () => {
    t = Number(el.slider.value);
    playing = false;
    setButton();
    pose(t);
    render();
  });
  controls.addEventListener('change', render);
  window.addEventListener('resize', () => {
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
    render();
  });
  pose(t);
  render();
  function frame(now) {
    if (playing) {
      if (last !== null) t += ((now - last) / 1000) * Number(el.speed.value);
      if (t > t1) t = t0 + ((t - t0) % (t1 - t0));
      last = now;
      pose(t);
      controls.update();
      render();
    } else last = null;
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);
  return { pose, render };
}

const data = JSON.parse(document.getElementById('walk-data').textContent);
const $ = (id) => document.getElementById(id);
try {
  start(data, { view: $('view'), play: $('play'), slider: $('slider'), time: $('time'), speed: $('speed'), follow: $('follow') });
} catch (e) {
  $('error').textContent = String(e && e.stack ? e.stack : e);
}
