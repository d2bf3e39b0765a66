// three.js reads animix's BVH output (tests/test_bvh_write.c): for every
// <name>.expect.json of a folder, BVHLoader parses <name>, an AnimationMixer
// plays its clip and each listed bone's quaternion (and position) at the
// listed times must be the source's within 1e-6 (rotations up to sign;
// positions relative to their size). Exit 77 (CTest: skipped) when three is
// not installed or there is nothing to read.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { difference, expectations, loadThree } from './common.mjs';

const { THREE, addon } = await loadThree('BVHLoader');
const { BVHLoader } = addon;
const TOLERANCE = 1e-6;
const dir = process.argv[2];
const expected = expectations(dir);
let failures = 0, compared = 0;
for (const expect of expected) {
  const result = new BVHLoader().parse(readFileSync(join(dir, expect.file), 'utf8'));
  const root = new THREE.Object3D();
  root.skeleton = result.skeleton;
  root.add(result.skeleton.bones[0]);
  const mixer = new THREE.AnimationMixer(root);
  const action = mixer.clipAction(result.clip);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  let worst = 0, count = 0;
  for (const track of expect.tracks) {
    const bone = result.skeleton.bones.find((b) => b.name === track.bone);
    if (!bone) {
      console.log(`${expect.file}: bone ${track.bone} not found by three.js`);
      failures++;
      continue;
    }
    if (track.path === 'position' && bone.parent !== root) continue; // BVHLoader adds OFFSETs to position channels
    track.times.forEach((t, j) => {
      mixer.setTime(t);
      const want = track.values[j];
      const got = track.path === 'quaternion' ? bone.quaternion.toArray() : bone.position.toArray();
      const d = difference(got, want, track.path === 'quaternion');
      count++;
      if (d > worst) worst = d;
      if (d > TOLERANCE && failures++ < 10)
        console.log(`${expect.file}: ${track.bone} ${track.path} at ${t}: three.js ${got}, animix ${want} (difference ${d})`);
    });
  }
  compared += count;
  console.log(`${expect.file}: ${count} values compared, largest difference ${worst.toExponential(2)}`);
}
console.log(`${expected.length} files, ${compared} values, ${failures} beyond ${TOLERANCE}`);
process.exit(failures ? 1 : 0);
