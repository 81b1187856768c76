// The exports in the field's own clients, in headless Chromium: three.js's
// GLTFLoader (with three's own copy of the meshopt decoder, for the
// compressed GLB) with @pixiv/three-vrm's VRMLoaderPlugin on the avatar's
// GLB (a VRM 1.0 humanoid of 55 bones), three.js's AnimationMixer on
// animation.glb, and @pixiv/three-vrm-animation on animation.vrma applied
// to that VRM. Bone positions are compared with the page's own forward
// kinematics (web/js/skeleton.js) of the same angles. An imported avatar
// with textures (tests/api/vrm0.mjs's shirt figure) is exported and loaded
// the same way, its images arriving as the materials' maps. three and
// three-vrm come from tests/node_modules, served to the page under
// /__interop/.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { close, open } from './harness.mjs';
import { makeVrm0, SHIRT_BLUE, SHIRT_YELLOW } from '../api/vrm0.mjs';

const MODULES = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', 'node_modules');
const IMPORTS = {
  three: '/__interop/three/build/three.module.js',
  'three/addons/': '/__interop/three/examples/jsm/',
  '@pixiv/three-vrm': '/__interop/@pixiv/three-vrm/lib/three-vrm.module.js',
  '@pixiv/three-vrm-animation': '/__interop/@pixiv/three-vrm-animation/lib/three-vrm-animation.module.js',
};
const PAGE = `<!doctype html><meta charset="utf-8"><title>interop</title>
<script type="importmap">${JSON.stringify({ imports: IMPORTS })}</script>`;

let srv;
let browser;
let page;
const problems = [];

before(async () => {
  ({ srv, browser, page } = await open(problems));
  await page.route(`${srv.url}/__interop/**`, async (route) => {
    const rel = new URL(route.request().url()).pathname.slice('/__interop/'.length);
    if (rel === 'index.html') {
      await route.fulfill({ contentType: 'text/html', body: PAGE });
      return;
    }
    const file = path.join(MODULES, rel);
    if (!file.startsWith(MODULES + path.sep)) throw new Error(`outside node_modules: ${rel}`);
    await route.fulfill({ contentType: 'text/javascript', body: await readFile(file) });
  });
  await page.goto(`${srv.url}/__interop/index.html`);
});

after(() => close({ browser, srv }));

/** The middle frame of a sign's Motion JSON, as {bones, frame (degrees)}. */
async function middleFrame(id) {
  const motion = await (await fetch(`${srv.url}/api/v1/signs/${id}/motion`)).json();
  return { bones: motion.bones, frame: motion.frames[Math.floor(motion.frames.length / 2)] };
}

test('three-vrm loads the avatar as a VRM 1.0 humanoid of 55 bones in the pose of our FK', async () => {
  const { frame } = await middleFrame(48);
  const r = await page.evaluate(async (frame) => {
    const THREE = await import('three');
    const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
    const { MeshoptDecoder } = await import('three/addons/libs/meshopt_decoder.module.js');
    const { VRMLoaderPlugin } = await import('@pixiv/three-vrm');
    const sk = await import('/js/skeleton.js');
    const loader = new GLTFLoader().setMeshoptDecoder(MeshoptDecoder);
    loader.register((parser) => new VRMLoaderPlugin(parser));
    const gltf = await loader.loadAsync('/api/v1/avatars/default/model.glb');
    const vrm = gltf.userData.vrm;
    const avatar = await (await fetch('/api/v1/avatars/default')).json();
    const skel = sk.createSkeleton(avatar.skeleton);
    const names = skel.bones.map((b) => b.name);
    const found = names.filter((n) => vrm.humanoid.getRawBoneNode(n)?.name === n);
    const worldOf = () => {
      vrm.scene.updateMatrixWorld(true);
      return names.map((n) => vrm.humanoid.getRawBoneNode(n).getWorldPosition(new THREE.Vector3()).toArray());
    };
    const fkOf = (pose) => sk.forwardKinematics(skel, pose).map((g) => [g[12], g[13], g[14]]);
    const rest = { vrm: worldOf(), fk: fkOf(null) };
    // The same angles through three-vrm's normalised humanoid, which VRM
    // applications drive: rotations as quaternions of each bone's order.
    const pose = new Float32Array(frame.map((d) => (d * Math.PI) / 180));
    const normalized = {};
    skel.bones.forEach((b, i) => {
      const e = new THREE.Euler(pose[3 * i], pose[3 * i + 1], pose[3 * i + 2], b.order);
      normalized[b.name] = { rotation: new THREE.Quaternion().setFromEuler(e).toArray() };
    });
    vrm.humanoid.setNormalizedPose(normalized);
    vrm.update(0);
    const posed = { vrm: worldOf(), fk: fkOf(pose) };
    // Expressions drive the ARKit morph targets they are made of.
    const mesh = vrm.scene.getObjectByProperty('type', 'SkinnedMesh');
    const morph = (name) => mesh.morphTargetInfluences[mesh.morphTargetDictionary[name]];
    const weights = {};
    for (const [expr, targets] of [['aa', ['jawOpen']], ['blink', ['eyeBlinkLeft', 'eyeBlinkRight']],
      ['blinkLeft', ['eyeBlinkLeft', 'eyeBlinkRight']], ['ou', ['mouthPucker']], ['cheekPuff', ['cheekPuff']]]) {
      vrm.expressionManager.resetValues();
      vrm.expressionManager.setValue(expr, 1);
      vrm.update(0);
      weights[expr] = targets.map(morph);
    }
    return {
      meta: vrm.meta, names, found, rest, posed, weights,
      presets: Object.keys(vrm.expressionManager.presetExpressionMap),
      custom: Object.keys(vrm.expressionManager.customExpressionMap).length,
      morphs: avatar.morphs.length,
    };
  }, frame);

  assert.equal(r.meta.metaVersion, '1');
  assert.equal(r.meta.licenseUrl, 'https://vrm.dev/licenses/1.0/');
  assert.equal(r.names.length, 55);
  assert.deepEqual(r.found, r.names, 'every bone is the VRM human bone of its name');
  for (const which of ['rest', 'posed']) {
    let worst = 0;
    r[which].vrm.forEach((p, i) => {
      worst = Math.max(worst, Math.hypot(...p.map((v, k) => v - r[which].fk[i][k])));
    });
    console.log(`three-vrm ${which}: largest bone position difference from our FK ${worst.toExponential(2)} m`);
    assert.ok(worst < 1e-5, `${which}: ${worst} m`);
  }
  // The posed check means something only if the pose is not the rest pose.
  const moved = Math.max(...r.posed.fk.map((p, i) => Math.hypot(...p.map((v, k) => v - r.rest.fk[i][k]))));
  assert.ok(moved > 0.1, `the sign's middle frame moves a bone ${moved} m`);
  for (const p of ['aa', 'ih', 'ou', 'ee', 'oh', 'blink', 'blinkLeft', 'blinkRight', 'happy', 'sad', 'angry', 'surprised']) {
    assert.ok(r.presets.includes(p), `preset ${p}`);
  }
  assert.equal(r.custom, r.morphs, 'one custom expression per morph target');
  assert.deepEqual(r.weights.aa, [1]);
  assert.deepEqual(r.weights.blink, [1, 1]);
  assert.deepEqual(r.weights.blinkLeft, [1, 0]);
  assert.deepEqual(r.weights.ou, [1]);
  assert.deepEqual(r.weights.cheekPuff, [1]);
  assert.deepEqual(problems, []);
});

/**
 * Plays `glbPath` with three.js's AnimationMixer and, every few frames,
 * compares each bone's world position with our FK of the same frame of the
 * Motion JSON at `jsonPath`, and each morph weight with the JSON's, on
 * avatar `avatarId`'s skeleton.
 */
async function playAnimation(glbPath, jsonPath, avatarId = 'default') {
  return page.evaluate(async ({ glbPath, jsonPath, avatarId }) => {
    const THREE = await import('three');
    const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
    const sk = await import('/js/skeleton.js');
    const [gltf, motion, avatar] = await Promise.all([
      new GLTFLoader().loadAsync(glbPath),
      fetch(jsonPath).then((r) => r.json()),
      fetch(`/api/v1/avatars/${avatarId}`).then((r) => r.json()),
    ]);
    const skel = sk.createSkeleton(avatar.skeleton);
    const mixer = new THREE.AnimationMixer(gltf.scene);
    mixer.clipAction(gltf.animations[0]).play();
    const mesh = gltf.scene.getObjectByProperty('type', 'SkinnedMesh');
    const nodes = skel.bones.map((b) => gltf.scene.getObjectByName(b.name));
    let worstBone = 0;
    let worstMorph = 0;
    let moved = 0;
    let heaviest = 0;
    const rest = sk.forwardKinematics(skel, null);
    for (let f = 0; f < motion.frames.length; f += 3) {
      mixer.setTime(f / motion.fps);
      gltf.scene.updateMatrixWorld(true);
      const pose = new Float32Array(motion.frames[f].map((d) => (d * Math.PI) / 180));
      const fk = sk.forwardKinematics(skel, pose);
      nodes.forEach((node, i) => {
        const p = node.getWorldPosition(new THREE.Vector3());
        const g = fk[i];
        worstBone = Math.max(worstBone, Math.hypot(p.x - g[12], p.y - g[13], p.z - g[14]));
        moved = Math.max(moved, Math.hypot(g[12] - rest[i][12], g[13] - rest[i][13], g[14] - rest[i][14]));
      });
      motion.morphs.names.forEach((name, k) => {
        const w = motion.morphs.frames[f][k];
        heaviest = Math.max(heaviest, w);
        worstMorph = Math.max(worstMorph, Math.abs(mesh.morphTargetInfluences[mesh.morphTargetDictionary[name]] - w));
      });
    }
    return {
      worstBone, worstMorph, moved, heaviest, frames: motion.frames.length,
      duration: gltf.animations[0].duration, tracks: gltf.animations[0].tracks.length, bones: nodes.filter(Boolean).length,
    };
  }, { glbPath, jsonPath, avatarId });
}

for (const [what, glb, json] of [
  ['a sign', '/api/v1/signs/48/animation.glb', '/api/v1/signs/48/motion'],
  ['a sentence', '/api/v1/sequence/animation.glb?signs=48,60', '/api/v1/sequence?signs=48,60'],
]) {
  test(`AnimationMixer plays the animation.glb of ${what} in the pose and face of its Motion JSON`, async () => {
    const r = await playAnimation(glb, json);
    console.log(`${what}: ${r.frames} frames, ${r.tracks} tracks; largest bone difference ` +
                `${r.worstBone.toExponential(2)} m, largest morph difference ${r.worstMorph.toExponential(2)}`);
    assert.equal(r.bones, 55);
    assert.equal(r.tracks, 56, 'a rotation track per bone and one of morph weights');
    assert.ok(Math.abs(r.duration - (r.frames - 1) / 30) < 1e-4, `duration ${r.duration}`);
    assert.ok(r.moved > 0.1, `the motion moves a bone ${r.moved} m from rest`);
    assert.ok(r.heaviest > 0.1, `a morph reaches ${r.heaviest}`);
    assert.ok(r.worstBone < 1e-3, `${r.worstBone} m`);
    // The JSON's weights are rounded to 3 decimals.
    assert.ok(r.worstMorph <= 5e-4 + 1e-6, `${r.worstMorph}`);
    assert.deepEqual(problems, []);
  });
}

test('GLTFLoader with its MeshoptDecoder reads the compressed GLB as the plain one, within 0.5 mm', async () => {
  const r = await page.evaluate(async () => {
    const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
    const { MeshoptDecoder } = await import('three/addons/libs/meshopt_decoder.module.js');
    const loader = new GLTFLoader().setMeshoptDecoder(MeshoptDecoder);
    const url = '/api/v1/avatars/default/model.glb';
    const [packed, plain] = await Promise.all([loader.loadAsync(url), loader.loadAsync(`${url}?compress=none`)]);
    const geometry = (g) => g.scene.getObjectByProperty('type', 'SkinnedMesh').geometry;
    const a = geometry(plain);
    const b = geometry(packed);
    // Largest distance between the vertices of two (possibly interleaved) attributes.
    const worst = (x, y) => {
      let w = 0;
      for (let i = 0; i < x.count; i++) {
        w = Math.max(w, Math.hypot(x.getX(i) - y.getX(i), x.getY(i) - y.getY(i), x.getZ(i) - y.getZ(i)));
      }
      return w;
    };
    let normal = 1;
    for (let i = 0; i < a.attributes.normal.count; i++) {
      const [p, q] = [a, b].map((g) => [g.attributes.normal.getX(i), g.attributes.normal.getY(i), g.attributes.normal.getZ(i)]);
      normal = Math.min(normal, (p[0] * q[0] + p[1] * q[1] + p[2] * q[2]) / Math.hypot(...p) / Math.hypot(...q));
    }
    return {
      counts: [a, b].map((g) => g.attributes.position.count),
      targets: [a, b].map((g) => g.morphAttributes.position.length),
      index: [a, b].map((g) => g.index.count),
      position: worst(a.attributes.position, b.attributes.position),
      morph: Math.max(...a.morphAttributes.position.map((m, t) => worst(m, b.morphAttributes.position[t]))),
      normalDegrees: (Math.acos(Math.min(1, normal)) * 180) / Math.PI,
    };
  });
  console.log(`three.js, compressed vs plain: position ${(r.position * 1000).toFixed(3)} mm, ` +
              `morph ${(r.morph * 1000).toFixed(3)} mm, normal ${r.normalDegrees.toFixed(2)} deg`);
  assert.equal(r.counts[0], r.counts[1]);
  assert.ok(r.counts[0] > 10000);
  assert.equal(r.targets[0], r.targets[1]);
  assert.ok(r.targets[0] >= 20);
  assert.equal(r.index[0], r.index[1]);
  assert.ok(r.position < 0.5e-3 && r.morph < 0.5e-3, `${r.position} m, ${r.morph} m`);
  assert.ok(r.normalDegrees < 2, `${r.normalDegrees} degrees`);
  assert.deepEqual(problems, []);
});

test('three-vrm-animation plays animation.vrma on the VRM in the pose and face of the Motion JSON', async () => {
  const r = await page.evaluate(async () => {
    const THREE = await import('three');
    const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
    const { MeshoptDecoder } = await import('three/addons/libs/meshopt_decoder.module.js');
    const { VRMLoaderPlugin } = await import('@pixiv/three-vrm');
    const { VRMAnimationLoaderPlugin, createVRMAnimationClip } = await import('@pixiv/three-vrm-animation');
    const sk = await import('/js/skeleton.js');
    const loader = new GLTFLoader().setMeshoptDecoder(MeshoptDecoder);
    loader.register((parser) => new VRMLoaderPlugin(parser));
    loader.register((parser) => new VRMAnimationLoaderPlugin(parser));
    const [model, vrma, motion, avatar] = await Promise.all([
      loader.loadAsync('/api/v1/avatars/default/model.glb'),
      loader.loadAsync('/api/v1/signs/48/animation.vrma'),
      fetch('/api/v1/signs/48/motion').then((x) => x.json()),
      fetch('/api/v1/avatars/default').then((x) => x.json()),
    ]);
    const vrm = model.userData.vrm;
    const skel = sk.createSkeleton(avatar.skeleton);
    const clip = createVRMAnimationClip(vrma.userData.vrmAnimations[0], vrm);
    const mixer = new THREE.AnimationMixer(vrm.scene);
    mixer.clipAction(clip).play();
    const mesh = vrm.scene.getObjectByProperty('type', 'SkinnedMesh');
    let worstBone = 0;
    let worstMorph = 0;
    let heaviest = 0;
    for (let f = 0; f < motion.frames.length; f += 2) {
      mixer.setTime(f / motion.fps);
      vrm.update(0);
      vrm.scene.updateMatrixWorld(true);
      const fk = sk.forwardKinematics(skel, new Float32Array(motion.frames[f].map((d) => (d * Math.PI) / 180)));
      skel.bones.forEach((b, i) => {
        const p = vrm.humanoid.getRawBoneNode(b.name).getWorldPosition(new THREE.Vector3());
        worstBone = Math.max(worstBone, Math.hypot(p.x - fk[i][12], p.y - fk[i][13], p.z - fk[i][14]));
      });
      motion.morphs.names.forEach((name, k) => {
        const w = motion.morphs.frames[f][k];
        heaviest = Math.max(heaviest, w);
        worstMorph = Math.max(worstMorph, Math.abs(mesh.morphTargetInfluences[mesh.morphTargetDictionary[name]] - w));
      });
    }
    return { worstBone, worstMorph, heaviest, tracks: clip.tracks.length };
  });
  console.log(`animation.vrma: ${r.tracks} tracks; largest bone difference ${r.worstBone.toExponential(2)} m, ` +
              `largest morph difference ${r.worstMorph.toExponential(2)}`);
  assert.ok(r.tracks >= 55, `${r.tracks} tracks`);
  assert.ok(r.heaviest > 0.1);
  assert.ok(r.worstBone < 1e-3, `${r.worstBone} m`);
  assert.ok(r.worstMorph <= 5e-4 + 1e-6, `${r.worstMorph}`);
  assert.deepEqual(problems, []);
});

test('a textured imported avatar: model.glb (both forms) and animation.glb give three.js its images as material.map, and the animation its pose', async () => {
  const token = execFileSync(srv.zhestd, ['token', 'create', 'interop', '--db', srv.db, '--schema', srv.schema], { encoding: 'utf8' }).trim();
  const posted = await fetch(`${srv.url}/api/v1/avatars?name=Shirt%20figure`, {
    method: 'POST', headers: { authorization: `Bearer ${token}`, 'content-type': 'model/gltf-binary' }, body: makeVrm0({ texture: true }),
  });
  assert.equal(posted.status, 201, await posted.clone().text());
  const { id } = await posted.json();
  const urls = [`/api/v1/avatars/${id}/model.glb`, `/api/v1/avatars/${id}/model.glb?compress=none`, `/api/v1/signs/48/animation.glb?avatar=${id}`];
  const found = await page.evaluate(async (urls) => {
    const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
    const { MeshoptDecoder } = await import('three/addons/libs/meshopt_decoder.module.js');
    const loader = new GLTFLoader().setMeshoptDecoder(MeshoptDecoder);
    // The pixel at (x, y) of a texture's image, as the page's 2D canvas reads it back.
    const pixel = (image, x, y) => {
      const c = new OffscreenCanvas(image.width, image.height).getContext('2d');
      c.drawImage(image, 0, 0);
      return [...c.getImageData(x, y, 1, 1).data.subarray(0, 3)];
    };
    const out = {};
    for (const url of urls) {
      const gltf = await loader.loadAsync(url);
      const maps = [];
      gltf.scene.traverse((o) => {
        const map = o.isMesh && o.material.map;
        if (!map) return;
        const { width, height } = map.image;
        maps.push({ width, height, uvs: o.geometry.attributes.uv?.count ?? 0, skinned: o.isSkinnedMesh,
          left: pixel(map.image, 1, height >> 1), right: pixel(map.image, width - 2, height >> 1) });
      });
      out[url] = maps.sort((a, b) => a.width - b.width);
    }
    return out;
  }, urls);
  // The fixture's images (tests/api/vrm0.mjs TEXTURED): the belt 4x4 grey, the shirt 8x8, its
  // left half blue and its right half yellow.
  const near = (got, want) => got.every((c, k) => Math.abs(c - want[k]) <= 2);
  for (const url of urls) {
    const maps = found[url];
    assert.deepEqual(maps.map((m) => [m.width, m.height]), [[4, 4], [8, 8]], url);
    assert.ok(maps.every((m) => m.uvs > 0 && m.skinned), `${url}: ${JSON.stringify(maps)}`);
    assert.ok(near(maps[0].left, [200, 200, 200]) && near(maps[0].right, [200, 200, 200]), `${url}: belt ${maps[0].left}`);
    assert.ok(near(maps[1].left, SHIRT_BLUE) && near(maps[1].right, SHIRT_YELLOW), `${url}: shirt ${maps[1].left} ${maps[1].right}`);
  }
  const r = await playAnimation(urls[2], `/api/v1/signs/48/motion?avatar=${id}`, id);
  console.log(`textured ${id}: ${r.frames} frames, ${r.bones} bones; largest bone difference ${r.worstBone.toExponential(2)} m`);
  assert.equal(r.bones, 53, 'the figure has no upper chest or jaw');
  assert.ok(r.moved > 0.1, `the motion moves a bone ${r.moved} m from rest`);
  assert.ok(r.worstBone < 1e-3, `${r.worstBone} m`);
  assert.deepEqual(problems, []);
});
