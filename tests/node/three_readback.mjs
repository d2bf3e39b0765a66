// three.js reads animix's glTF output (tests/test_gltf_write.c): for every
// <name>.expect.json of a folder, GLTFLoader parses <name>.glb, an
// AnimationMixer plays each animation alone (LoopOnce, clamped) and the
// animated nodes' translation / rotation / scale at the listed times must be
// the values animix gave for the source file there, within 1e-6 (relative
// to the value's size for vectors; rotations up to sign). Exit 77 (CTest:
// skipped) when three is not installed or there is nothing to read.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { difference, expectations, loadThree } from './common.mjs';

const { THREE, addon } = await loadThree('GLTFLoader');
const { GLTFLoader } = addon;
const TOLERANCE = 1e-6;
const dir = process.argv[2];
const expected = expectations(dir);

function parse(path) {
  const bytes = readFileSync(path);
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
}

function value(object, path) {
  if (path === 'translation') return object.position.toArray();
  if (path === 'rotation') return object.quaternion.toArray();
  return object.scale.toArray();
}

let failures = 0, compared = 0;
for (const expect of expected) {
  const gltf = await parse(join(dir, expect.file));
  const json = gltf.parser.json;
  let worst = 0, count = 0;
  for (const anim of expect.animations) {
    const clip = gltf.animations.find((c) => c.name === anim.name);
    if (!clip) {
      console.log(`${expect.file}: animation '${anim.name}' not found by three.js`);
      failures++;
      continue;
    }
    const targets = [];
    for (const track of anim.tracks) {
      const index = json.nodes.findIndex((n) => n.name === track.node);
      targets.push(index < 0 ? null : await gltf.parser.getDependency('node', index));
    }
    const mixer = new THREE.AnimationMixer(gltf.scene);
    const action = mixer.clipAction(clip);
    action.setLoop(THREE.LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    anim.times.forEach((t, j) => {
      mixer.setTime(t);
      anim.tracks.forEach((track, k) => {
        if (!targets[k]) {
          failures++;
          return;
        }
        const d = difference(value(targets[k], track.path), track.values[j], track.path === 'rotation');
        count++;
        if (d > worst) worst = d;
        if (d > TOLERANCE && failures++ < 10)
          console.log(`${expect.file}: '${anim.name}' ${track.node} ${track.path} at ${t}: three.js ` +
                      `${value(targets[k], track.path)}, animix ${track.values[j]} (difference ${d})`);
      });
    });
    mixer.stopAllAction();
  }
  compared += count;
  console.log(`${expect.file}: ${count} values compared, largest difference ${worst.toExponential(2)}`);
}
console.log(`${expected.length} files, ${compared} values, ${failures} beyond ${TOLERANCE}`);
process.exit(failures ? 1 : 0);
