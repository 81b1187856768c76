// The renderer's GPU objects across avatar switches, on a fake WebGL2
// context that hands out numbered objects, counts what is created and
// deleted, and records what each draw call has bound. One avatar's worth is
// counted by hand from the fixtures: makeSceneGlb's mesh (an arm without an
// image and a hat with a PNG: two groups, one image) and makeGlb's (the arm
// alone, no image); both have 3 skeleton bones.
import { test } from 'node:test';
import assert from 'node:assert/strict';

import { loadGlb } from '../../web/js/glb.js';
import { readSkinnedMesh } from '../../web/js/model.js';
import { Renderer } from '../../web/js/renderer.js';
import { createSkeleton } from '../../web/js/skeleton.js';
import { encodePng } from '../browser/png.mjs';
import { SKELETON, makeGlb, makeSceneGlb } from './glb-fixture.mjs';

const KINDS = ['Buffer', 'VertexArray', 'Texture'];

/**
 * A WebGL2 stand-in: GL constants are distinct numbers, create*() returns
 * a fresh {kind, id}, delete*() of an object not live (never made, or
 * deleted already) throws, and so does binding one. Each draw records the
 * bound VAO and the textures on units 0 and 1, and whether they were live.
 */
function fakeGl() {
  const live = new Set();
  const made = Object.fromEntries(KINDS.map((k) => [k, 0]));
  const deleted = Object.fromEntries(KINDS.map((k) => [k, 0]));
  const draws = [];
  const units = {};
  let unit = 0;
  let vao = null;
  const check = (obj, what) => {
    if (obj !== null && !live.has(obj)) throw new Error(`${what} of an object not live: ${JSON.stringify(obj)}`);
  };
  const own = {
    live,
    made,
    deleted,
    draws,
    drawingBufferWidth: 4,
    drawingBufferHeight: 3,
    getShaderParameter: () => true,
    getProgramParameter: (p, name) => (name === gl.ACTIVE_UNIFORMS ? 0 : true),
    activeTexture: (u) => { unit = u - gl.TEXTURE0; },
    bindTexture: (target, t) => { check(t, 'bindTexture'); units[unit] = t; },
    bindVertexArray: (v) => { check(v, 'bindVertexArray'); vao = v; },
    bindBuffer: (target, b) => check(b, 'bindBuffer'),
    drawElements: () => draws.push({ vao, textures: [units[0], units[1]] }),
    drawArrays: () => draws.push({ vao, textures: [] }),
  };
  let next = 1;
  for (const kind of KINDS) {
    own[`create${kind}`] = () => {
      const obj = { kind, id: next++ };
      live.add(obj);
      made[kind]++;
      return obj;
    };
    own[`delete${kind}`] = (obj) => {
      if (obj?.kind !== kind) throw new Error(`delete${kind} of ${JSON.stringify(obj)}`);
      check(obj, `delete${kind}`);
      live.delete(obj);
      deleted[kind]++;
    };
  }
  let constant = 0x1000;
  const constants = {};
  const gl = new Proxy(own, {
    get(target, name) {
      if (name in target) return target[name];
      const texture = typeof name === 'string' && /^TEXTURE(\d+)$/.exec(name);
      if (texture) return 0x84c0 + Number(texture[1]);
      if (typeof name === 'string' && /^[A-Z0-9_]+$/.test(name)) return (constants[name] ??= constant++);
      return () => ({}); // shaders, programs, uploads: not counted
    },
  });
  return gl;
}

const liveCount = (gl) => Object.fromEntries(KINDS.map((k) => [k, [...gl.live].filter((o) => o.kind === k).length]));

function renderer(skinning) {
  const gl = fakeGl();
  const canvas = { clientWidth: 4, clientHeight: 3, width: 0, height: 0, getContext: () => gl };
  return { gl, renderer: new Renderer(canvas, [1, 1, 1], skinning) };
}

const camera = { mirror: false, matrix: () => new Float32Array(16), eye: () => [0, 0, 3] };

async function avatars() {
  const skeleton = createSkeleton(SKELETON);
  const scene = readSkinnedMesh(await loadGlb(makeSceneGlb(encodePng(2, 2, () => [255, 0, 0]))), skeleton);
  const arm = readSkinnedMesh(await loadGlb(makeGlb()), skeleton);
  assert.equal(scene.images.length, 1);
  assert.equal(arm.images.length, 0);
  // Stand-ins for the ImageBitmaps: the fake uploads nothing.
  return [{ mesh: scene, images: [{}] }, { mesh: arm, images: [] }];
}

// The floor: one VAO with one buffer, made once by the constructor.
const FLOOR = { Buffer: 1, VertexArray: 1, Texture: 0 };
// Per avatar: a VAO; position, normal, colour, uv and index buffers (+ joints
// and weights on the GPU); the plain white texture and one per image (+ the
// joint matrix texture on the GPU).
const worth = (images, gpu) => ({ Buffer: gpu ? 7 : 5, VertexArray: 1, Texture: 1 + images + (gpu ? 1 : 0) });
const plus = (a, b) => Object.fromEntries(KINDS.map((k) => [k, a[k] + b[k]]));

for (const skinning of ['cpu', 'gpu']) {
  test(`${skinning} skinning: after N avatar switches only the last avatar's objects are live`, async () => {
    const [scene, arm] = await avatars();
    const { gl, renderer: r } = renderer(skinning);
    const gpu = skinning === 'gpu';
    assert.deepEqual(liveCount(gl), FLOOR);
    const switches = 6;
    for (let n = 0; n < switches; n++) {
      const { mesh, images } = n % 2 ? arm : scene;
      r.setMesh(mesh, images);
      assert.deepEqual(liveCount(gl), plus(FLOOR, worth(images.length, gpu)), `after switch ${n + 1}`);
    }
    // Every object made for the five avatars left behind was deleted, once (the fake throws on a second delete).
    const madeForAvatars = plus(worth(1, gpu), worth(0, gpu));
    for (const k of KINDS) {
      assert.equal(gl.made[k], FLOOR[k] + (switches / 2) * madeForAvatars[k], `${k} made`);
      assert.equal(gl.deleted[k], gl.made[k] - FLOOR[k] - worth(0, gpu)[k], `${k} deleted`);
    }
  });

  test(`${skinning} skinning: drawing after a switch binds only the new avatar's live objects`, async () => {
    const [scene, arm] = await avatars();
    const { gl, renderer: r } = renderer(skinning);
    r.setMesh(scene.mesh, scene.images);
    r.render(camera);
    const before = new Set(gl.live);
    r.setMesh(arm.mesh, arm.images);
    const fresh = [...gl.live].filter((o) => !before.has(o));
    gl.draws.length = 0;
    r.render(camera);
    const [floor, ...mesh] = gl.draws;
    assert.equal(floor.vao.kind, 'VertexArray');
    assert.equal(mesh.length, arm.mesh.groups.length);
    for (const d of mesh) {
      assert.ok(fresh.includes(d.vao), 'the new avatar\'s VAO');
      assert.ok(fresh.includes(d.textures[0]), 'the new avatar\'s colour texture');
      if (skinning === 'gpu') assert.ok(fresh.includes(d.textures[1]), 'the new avatar\'s joint texture');
    }
    // Updates after the switch write the new avatar's buffers (the fake throws on binding a deleted one).
    const n = arm.mesh.positions.length;
    if (skinning === 'gpu') {
      r.updateMorph(new Float32Array(n));
      r.updateJoints(new Float32Array(16 * 3));
    } else {
      r.updateSkin(new Float32Array(n), new Float32Array(n));
    }
  });
}
