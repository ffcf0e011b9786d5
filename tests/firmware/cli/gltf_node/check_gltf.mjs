// Checks one glTF/GLB file with the Khronos validator and three.js's
// GLTFLoader under node, and prints what they found as one JSON object:
//   node check_gltf.mjs FILE T1,T2,...
// {"validator": {errors, warnings, infos, messages: [...]},
//  "three": {nodes: {name: {targets: [names], vertices, moved: {target: max |d| (m)}}},
//            duration, weights: {name: [[w0..w51] at T1, ...]}}}
// three.js needs no DOM here: GLTFLoader.parse() takes the file's bytes,
// and the only resource it fetches is the .gltf's data: URI buffer (node's
// fetch reads data: URIs); its FileLoader reports progress with the
// browser's ProgressEvent, the one global node lacks, given here as a
// plain Event with the same fields. Textures would need a DOM; mien writes none.
import { readFileSync } from 'node:fs';
import validator from 'gltf-validator';
import { AnimationMixer, LoopOnce } from 'three';

globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, init);
  }
};
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

const [file, timesArg = ''] = process.argv.slice(2);
const bytes = readFileSync(file);
const times = timesArg ? timesArg.split(',').map(Number) : [];

const report = await validator.validateBytes(new Uint8Array(bytes), { uri: file, maxIssues: 50 });
const issues = report.issues;
const out = {
  validator: {
    errors: issues.numErrors, warnings: issues.numWarnings, infos: issues.numInfos,
    messages: issues.messages.map((m) => `${m.severity} ${m.code} ${m.pointer ?? ''}: ${m.message}`),
  },
};

const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
const meshes = {};
gltf.scene.traverse((o) => { if (o.isMesh) meshes[o.name] = o; });
const nodes = {};
for (const [name, mesh] of Object.entries(meshes)) {
  const dict = mesh.morphTargetDictionary ?? {};
  const names = Object.keys(dict).sort((a, b) => dict[a] - dict[b]);
  const morphs = mesh.geometry.morphAttributes.position ?? [];
  const moved = {};
  names.forEach((n, i) => {
    const a = morphs[i].array;
    let m = 0;
    for (let k = 0; k < a.length; ++k) m = Math.max(m, Math.abs(a[k]));
    moved[n] = m;
  });
  nodes[name] = { targets: names, vertices: mesh.geometry.attributes.position.count, moved };
}
const clip = gltf.animations[0];
const mixer = new AnimationMixer(gltf.scene);
let action = null;
if (clip) {
  // Played once and held at the end, so the last keyframe's time is the last frame, not frame 0 again.
  action = mixer.clipAction(clip);
  action.setLoop(LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
}
const weights = {};
for (const name of Object.keys(meshes)) weights[name] = [];
for (const t of times) {
  action?.reset();  // a finished LoopOnce action stays paused: start it again for each sample
  mixer.setTime(t);
  for (const [name, mesh] of Object.entries(meshes)) weights[name].push(Array.from(mesh.morphTargetInfluences ?? []));
}
out.three = { nodes, duration: clip ? clip.duration : 0, tracks: clip ? clip.tracks.map((t) => t.name) : [], weights };
process.stdout.write(JSON.stringify(out) + '\n');
