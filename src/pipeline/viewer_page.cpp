// facexfer — the batch's 3D viewer: one static page that loads any target's .glb with three.js
// (classic scripts copied next to it, so it needs no network).
namespace fx::pipeline {

extern const char* const kViewerHtml;
const char* const kViewerHtml = R"html(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>facexfer viewer</title>
<style>
 html, body { margin: 0; height: 100%; font: 13px system-ui, sans-serif; background: #303030; color: #eee; }
 #view { position: absolute; left: 0; top: 0; right: 300px; bottom: 0; }
 #panel { position: absolute; top: 0; right: 0; width: 300px; bottom: 0; overflow-y: auto; background: #262626; padding: 8px; box-sizing: border-box; }
 #panel label { display: flex; justify-content: space-between; gap: 6px; margin: 2px 0; }
 #panel input[type=range] { width: 130px; }
 button { margin: 2px 4px 6px 0; } #status { color: #9c9; margin-bottom: 6px; } #errors { color: #f88; }
 #open { display: none; margin: 8px 0; }
</style></head><body>
<div id="view"></div>
<div id="panel">
 <div id="status">loading…</div><div id="errors"></div>
 <div id="open">This page was opened from file://, where browsers do not let a page read files itself.
  Open the target's .glb here (or serve the folder, e.g. <code>python3 -m http.server</code>):
  <input type="file" id="file" accept=".glb"></div>
 <div><button id="play" disabled>play animation</button><button id="reset">all weights 0</button>
  <button id="overlay" disabled>target overlay</button></div>
 <div id="sliders"></div>
</div>
<script src="three/three.min.js"></script>
<script src="three/GLTFLoader.js"></script>
<script src="three/OrbitControls.js"></script>
<script>
'use strict';
const errors = [];
function report_error(message) {
  errors.push(String(message));
  document.getElementById('errors').textContent = errors.join('\n');
  document.body.dataset.errors = errors.length;
}
window.addEventListener('error', e => report_error(e.message));
window.addEventListener('unhandledrejection', e => report_error(e.reason && e.reason.message ? e.reason.message : e.reason));
const console_error = console.error.bind(console);
console.error = (...args) => { report_error(args.join(' ')); console_error(...args); };

const params = new URLSearchParams(location.search);
const name = params.get('target');
const status = document.getElementById('status');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
const view = document.getElementById('view');
renderer.setPixelRatio(1);
renderer.setSize(view.clientWidth, view.clientHeight);
renderer.setClearColor(0x303030);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 0.6));
const key = new THREE.DirectionalLight(0xffffff, 0.7);
scene.add(key);
const camera = new THREE.PerspectiveCamera(25, view.clientWidth / view.clientHeight, 0.001, 1e7);
scene.add(camera);
camera.add(key);
key.position.set(-0.4, 0.5, 1);
const controls = new THREE.OrbitControls(camera, renderer.domElement);
const clock = new THREE.Clock();
let mixer = null, action = null, face = null, overlay = null;
// Drawn only when something changed (a slider, the camera, the window, a playing animation):
// an idle page costs nothing, also on software GL.
let dirty = true, frames = 0;
function redraw() { dirty = true; }
controls.addEventListener('change', redraw);

function frame(object, info) {
  const box = new THREE.Box3().setFromObject(object);
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  let centre = sphere.center, radius = sphere.radius;
  let direction = new THREE.Vector3(0, 0, -1), up = new THREE.Vector3(0, 1, 0);
  if (info && info.view) {
    direction = new THREE.Vector3().fromArray(info.view.direction).normalize();
    up = new THREE.Vector3().fromArray(info.view.up).normalize();
    if (info.view.radius > 0) { centre = new THREE.Vector3().fromArray(info.view.center); radius = info.view.radius * 1.3; }
  }
  const distance = radius / Math.sin(camera.fov / 2 * Math.PI / 180);
  camera.position.copy(centre).addScaledVector(direction, -distance);
  camera.up.copy(up);
  camera.near = distance / 100; camera.far = distance * 100; camera.updateProjectionMatrix();
  controls.target.copy(centre);
  controls.update();
}

function show(gltf, info) {
  scene.add(gltf.scene);
  // One three.js mesh per glTF primitive (material group), all sharing the morph targets; each
  // keeps the material the file gives it (see-through shells blended).
  const faces = [];
  gltf.scene.traverse(o => { if (o.isMesh && o.morphTargetDictionary) faces.push(o); });
  if (!faces.length) { report_error('no mesh with morph targets in the file'); redraw(); return; }
  face = faces[0];
  frame(gltf.scene, info);
  const sliders = document.getElementById('sliders');
  const names = Object.keys(face.morphTargetDictionary).sort((a, b) => face.morphTargetDictionary[a] - face.morphTargetDictionary[b]);
  for (const n of names) {
    const label = document.createElement('label');
    label.innerHTML = '<span>' + n + '</span>';
    const input = document.createElement('input');
    Object.assign(input, { type: 'range', min: 0, max: 1, step: 0.01, value: 0 });
    input.dataset.name = n;
    input.addEventListener('input', () => { for (const f of faces) f.morphTargetInfluences[f.morphTargetDictionary[n]] = parseFloat(input.value); redraw(); });
    label.appendChild(input);
    sliders.appendChild(label);
  }
  document.getElementById('reset').onclick = () => sliders.querySelectorAll('input').forEach(i => { i.value = 0; i.dispatchEvent(new Event('input')); });
  if (gltf.animations.length) {
    mixer = new THREE.AnimationMixer(gltf.scene);
    action = mixer.clipAction(gltf.animations[0]);
    const play = document.getElementById('play');
    play.disabled = false;
    play.onclick = () => { if (action.isRunning()) { action.stop(); } else { action.reset().play(); } redraw(); };
    if (params.get('play') === '1') action.play();
  }
  // weights=name:value,...: as if the sliders had been moved (used by the browser test).
  for (const pair of (params.get('weights') || '').split(',').filter(Boolean)) {
    const [n, v] = pair.split(':');
    const input = sliders.querySelector('input[data-name="' + n + '"]');
    if (!input) { report_error('no expression named ' + n); continue; }
    input.value = v;
    input.dispatchEvent(new Event('input'));
  }
  status.textContent = 'ready: ' + names.length + ' expressions' + (gltf.animations.length ? ', animation' : '');
  document.body.dataset.materials = faces.map(f => f.material.name).join(',');
  if (params.get('probe') === '1') probe_landmarks();
  document.body.dataset.ready = names.length;
  redraw();
  // The target as a translucent overlay, when its surface was written beside the fit.
  new THREE.GLTFLoader().load(name + '/overlay/target.glb', t => {  // pipeline::kOverlayGlb
    overlay = t.scene;
    overlay.traverse(o => { if (o.isMesh) o.material = new THREE.MeshStandardMaterial({ color: 0x66aaff, transparent: true, opacity: 0.35, depthWrite: false,
                                                                   polygonOffset: true, polygonOffsetFactor: -2 }); });
    overlay.visible = params.get('overlay') === '1';
    scene.add(overlay);
    redraw();
    const button = document.getElementById('overlay');
    button.disabled = false;
    button.onclick = () => { overlay.visible = !overlay.visible; redraw(); };
  }, undefined, () => {});
}

// probe=1: the fitted landmarks (landmarks.json beside the .glb) where the camera sees them, in
// data-landmark-view as [x, y] in half view heights from the view's centre, y up (so they do
// not depend on the window's size or shape): the browser test finds the eyes on a screenshot.
function probe_landmarks() {
  new THREE.FileLoader().setResponseType('json').load(name + '/landmarks.json', doc => {
    camera.updateMatrixWorld();  // the camera's pose as frame() set it, before the first render
    const pixels = {};
    for (const [n, v] of Object.entries(doc.landmarks || {})) {
      const p = new THREE.Vector3().fromArray(Array.isArray(v) ? v : v.xyz).project(camera);
      pixels[n] = [p.x * camera.aspect, p.y];
    }
    document.body.dataset.landmarkView = JSON.stringify(pixels);
  }, undefined, () => report_error('cannot load landmarks.json'));
}

function load_from_file() {
  document.getElementById('open').style.display = 'block';
  status.textContent = 'choose the .glb file';
  document.getElementById('file').addEventListener('change', e => {
    const file = e.target.files[0];
    if (!file) return;
    file.arrayBuffer().then(buffer => new THREE.GLTFLoader().parse(buffer, '', g => show(g, null), err => report_error(err)));
  });
}

if (!name) {
  load_from_file();
} else {
  document.title = 'facexfer viewer: ' + name;
  // THREE.FileLoader uses XMLHttpRequest, which (unlike fetch) also reads file:// when allowed.
  const info_request = new Promise(done => {
    const loader = new THREE.FileLoader();
    loader.setResponseType('json');
    loader.load(name + '/report.json', done, undefined, () => done(null));
  });
  new THREE.GLTFLoader().load(name + '/' + name + '.glb',
    gltf => info_request.then(info => show(gltf, info)),
    undefined,
    () => { if (location.protocol === 'file:') load_from_file(); else report_error('cannot load ' + name + '.glb'); });
}

function animate() {
  requestAnimationFrame(animate);
  const dt = clock.getDelta();
  if (action && action.isRunning()) dirty = true;  // before the update, so the last pose is drawn too
  if (mixer) mixer.update(dt);
  if (!dirty) return;
  dirty = false;
  renderer.render(scene, camera);
  document.body.dataset.frames = ++frames;  // frames drawn (the browser test checks an idle page draws none)
}
animate();
window.addEventListener('resize', () => {
  renderer.setSize(view.clientWidth, view.clientHeight);
  camera.aspect = view.clientWidth / view.clientHeight;
  camera.updateProjectionMatrix();
  redraw();
});
</script></body></html>
)html";

}  // namespace fx::pipeline
