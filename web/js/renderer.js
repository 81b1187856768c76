/**
 * Draws the avatar with WebGL2. Colours, texture coordinates and indices
 * go to the GPU once per avatar (setMesh, which frees the previous one's).
 * Skinning 'cpu' (the default, paper §7): the CPU-skinned positions and
 * normals are rewritten each frame with bufferSubData (updateSkin).
 * Skinning 'gpu': the morphed bind-pose positions go up when the morph
 * weights change (updateMorph) and the joint matrices each frame
 * (updateJoints); the vertex shader blends them.
 * Lighting: a sky/ground hemisphere plus a soft (wrapped) key light and a
 * dim fill, computed in linear RGB and encoded to sRGB at the end. A floor
 * disc with a soft contact shadow fades into the background.
 */
import { attributeBuffer, createProgram } from './gl.js';

const LOC = { position: 0, normal: 1, color: 2, uv: 3, joints: 4, weights: 5 };

/** Linear RGB to the sRGB curve, shared by both fragment shaders. */
const SRGB = `
vec3 toSrgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
vec3 hemisphere(vec3 n) {
  return mix(vec3(0.10, 0.09, 0.08), vec3(0.42, 0.46, 0.55), 0.5 + 0.5 * n.y);
}`;

/**
 * The mesh's vertex shader. With `gpu` it skins in the shader: each vertex
 * blends its four joints' JM_i · BM_i^-1, read from a float texture of one
 * row (four RGBA texels, the columns) per bone; without, the CPU has done it.
 */
const meshVs = (gpu) => `#version 300 es
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 aColor;
layout(location = 3) in vec2 aUv;
${gpu ? `layout(location = 4) in uvec4 aJoints;
layout(location = 5) in vec4 aWeights;
uniform highp sampler2D uJoints;
mat4 joint(uint j) {
  int row = int(j);
  return mat4(texelFetch(uJoints, ivec2(0, row), 0), texelFetch(uJoints, ivec2(1, row), 0),
              texelFetch(uJoints, ivec2(2, row), 0), texelFetch(uJoints, ivec2(3, row), 0));
}` : ''}
uniform mat4 uViewProj;
out vec3 vNormal;
out vec3 vColor;
out vec2 vUv;
out vec3 vWorld;
void main() {
${gpu ? `  mat4 s = aWeights.x * joint(aJoints.x) + aWeights.y * joint(aJoints.y)
         + aWeights.z * joint(aJoints.z) + aWeights.w * joint(aJoints.w);
  vec4 position = s * vec4(aPosition, 1.0);
  vNormal = mat3(s) * aNormal;` : `  vec4 position = vec4(aPosition, 1.0);
  vNormal = aNormal;`}
  vColor = aColor;
  vUv = aUv;
  vWorld = position.xyz;
  gl_Position = uViewProj * position;
}`;

const MESH_FS = `#version 300 es
precision highp float;
in vec3 vNormal;
in vec3 vColor;
in vec2 vUv;
in vec3 vWorld;
uniform sampler2D uBaseColor;
uniform vec3 uEye;
out vec4 outColor;
${SRGB}
const float EDGE_DARK = 0.25;
const float EDGE_WIDTH = 0.8;
const vec3 KEY_DIR = normalize(vec3(0.45, 0.75, 0.6));
const vec3 FILL_DIR = normalize(vec3(-0.6, 0.2, 0.4));
void main() {
  vec3 n = normalize(vNormal);
  vec3 albedo = vColor * texture(uBaseColor, vUv).rgb;
  float key = max((dot(n, KEY_DIR) + 0.25) / 1.25, 0.0); // wrapped: a soft terminator
  float fill = max(dot(n, FILL_DIR), 0.0);
  vec3 light = hemisphere(n) + key * vec3(1.05, 1.0, 0.92) + fill * vec3(0.12, 0.14, 0.18);
  // Silhouette darkening: surfaces turning away from the eye fade towards a
  // third of their light, so a hand's (and each finger's) outline shows as a
  // soft dark line over the face or chest behind it, skin on skin.
  float facing = clamp(dot(n, normalize(uEye - vWorld)), 0.0, 1.0);
  light *= mix(EDGE_DARK, 1.0, smoothstep(0.0, EDGE_WIDTH, facing));
  outColor = vec4(toSrgb(albedo * light), 1.0);
}`;

const FLOOR_VS = `#version 300 es
layout(location = 0) in vec3 aPosition;
uniform mat4 uViewProj;
out vec2 vXz;
void main() {
  vXz = aPosition.xz;
  gl_Position = uViewProj * vec4(aPosition, 1.0);
}`;

const FLOOR_FS = `#version 300 es
precision highp float;
in vec2 vXz;
uniform vec3 uBackground;
uniform float uRadius;
out vec4 outColor;
${SRGB}
vec3 toLinear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c));
}
void main() {
  vec2 d = vXz / vec2(0.42, 0.28); // wider across the shoulders than front to back
  float shadow = 1.0 - 0.45 * exp(-dot(d, d));
  vec3 c = toSrgb(toLinear(uBackground) * 0.86 * shadow);
  float rim = smoothstep(0.5 * uRadius, uRadius, length(vXz));
  outColor = vec4(mix(c, uBackground, rim), 1.0);
}`;

const FLOOR_RADIUS = 1.6;
const FLOOR_SEGMENTS = 64;

/** Triangles of a disc on y = 0, wound counter-clockwise seen from above. */
function discPositions(radius, segments) {
  const out = new Float32Array(segments * 9);
  for (let s = 0; s < segments; s++) {
    const a0 = (2 * Math.PI * s) / segments;
    const a1 = (2 * Math.PI * (s + 1)) / segments;
    out.set([0, 0, 0, radius * Math.cos(a0), 0, -radius * Math.sin(a0), radius * Math.cos(a1), 0, -radius * Math.sin(a1)], 9 * s);
  }
  return out;
}

export class Renderer {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {[number, number, number]} background sRGB 0..1, the page colour behind the canvas
   * @param {'cpu'|'gpu'} skinning where the vertices are skinned
   */
  constructor(canvas, background, skinning = 'cpu') {
    const gl = canvas.getContext('webgl2', { antialias: true });
    if (!gl) throw new Error('WebGL 2 is not available');
    this.gl = gl;
    this.canvas = canvas;
    this.background = background;
    this.gpu = skinning === 'gpu';
    this.meshProgram = createProgram(gl, meshVs(this.gpu), MESH_FS);
    this.floorProgram = createProgram(gl, FLOOR_VS, FLOOR_FS);
    this.floor = gl.createVertexArray();
    gl.bindVertexArray(this.floor);
    attributeBuffer(gl, LOC.position, 3, discPositions(FLOOR_RADIUS, FLOOR_SEGMENTS), gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    this.mesh = null;
    gl.enable(gl.DEPTH_TEST);
    gl.enable(gl.CULL_FACE);
  }

  /**
   * Uploads what never changes, once per avatar, after freeing the previous
   * avatar's buffers, VAO and textures. `images` are ImageBitmaps of the
   * base-colour textures mesh.groups name (each group of indices is drawn
   * with its own, or with plain vertex colours for image -1).
   */
  setMesh(mesh, images = []) {
    const { gl } = this;
    this.freeMesh();
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    const buffers = [];
    const attribute = (location, size, data, usage) => {
      buffers.push(attributeBuffer(gl, location, size, data, usage));
      return buffers.at(-1);
    };
    const plain = this.texture(null);
    const textures = images.map((image) => this.texture(image));
    this.mesh = {
      vao,
      buffers,
      textures: [plain, ...textures],
      groups: (mesh.groups || [{ start: 0, count: mesh.indices.length, image: -1 }]).map((g) => ({
        offset: 4 * g.start,
        count: g.count,
        texture: g.image >= 0 ? textures[g.image] : plain,
      })),
      positions: attribute(LOC.position, 3, mesh.positions, gl.DYNAMIC_DRAW),
      normals: attribute(LOC.normal, 3, mesh.normals, this.gpu ? gl.STATIC_DRAW : gl.DYNAMIC_DRAW),
    };
    attribute(LOC.color, 3, mesh.colors, gl.STATIC_DRAW);
    attribute(LOC.uv, 2, mesh.uvs, gl.STATIC_DRAW);
    if (this.gpu) {
      buffers.push(gl.createBuffer());
      gl.bindBuffer(gl.ARRAY_BUFFER, buffers.at(-1));
      gl.bufferData(gl.ARRAY_BUFFER, mesh.joints, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(LOC.joints);
      gl.vertexAttribIPointer(LOC.joints, 4, gl.UNSIGNED_BYTE, 0, 0);
      attribute(LOC.weights, 4, mesh.weights, gl.STATIC_DRAW);
      this.mesh.joints = this.jointTexture(mesh.inverseBind.length);
      this.mesh.textures.push(this.mesh.joints.tex);
    }
    buffers.push(gl.createBuffer());
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, buffers.at(-1));
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, mesh.indices, gl.STATIC_DRAW);
    gl.bindVertexArray(null);
  }

  /** Deletes the GPU objects setMesh made for the current mesh, if any; nothing is drawn until the next. */
  freeMesh() {
    if (!this.mesh) return;
    const { gl } = this;
    gl.deleteVertexArray(this.mesh.vao);
    for (const buffer of this.mesh.buffers) gl.deleteBuffer(buffer);
    for (const texture of this.mesh.textures) gl.deleteTexture(texture);
    this.mesh = null;
  }

  /** An sRGB texture from `image`, or 1x1 white so vertex colours show as they are. */
  texture(image) {
    const { gl } = this;
    const tex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, tex);
    if (image) {
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.SRGB8_ALPHA8, gl.RGBA, gl.UNSIGNED_BYTE, image);
      gl.generateMipmap(gl.TEXTURE_2D);
    } else {
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.SRGB8_ALPHA8, 1, 1, 0, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array([255, 255, 255, 255]));
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    }
    return tex;
  }

  /** A float texture of 4 x `bones` texels for the joint matrices (gpu skinning). */
  jointTexture(bones) {
    const { gl } = this;
    const tex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, tex);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, 4, bones);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    return { tex, bones };
  }

  /** Uploads the joint matrices, 16 floats per bone (gpu skinning). */
  updateJoints(matrices) {
    const { gl } = this;
    gl.bindTexture(gl.TEXTURE_2D, this.mesh.joints.tex);
    gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, 4, this.mesh.joints.bones, gl.RGBA, gl.FLOAT, matrices);
  }

  /** Replaces the bind-pose positions with morphed ones (gpu skinning). */
  updateMorph(positions) {
    const { gl } = this;
    gl.bindBuffer(gl.ARRAY_BUFFER, this.mesh.positions);
    gl.bufferSubData(gl.ARRAY_BUFFER, 0, positions);
  }

  /** Replaces the skinned positions and normals (same lengths as at setMesh). */
  updateSkin(positions, normals) {
    const { gl } = this;
    gl.bindBuffer(gl.ARRAY_BUFFER, this.mesh.positions);
    gl.bufferSubData(gl.ARRAY_BUFFER, 0, positions);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.mesh.normals);
    gl.bufferSubData(gl.ARRAY_BUFFER, 0, normals);
  }

  /** Matches the drawing buffer to the canvas's CSS size times devicePixelRatio. */
  resize() {
    const dpr = Math.min(globalThis.devicePixelRatio || 1, 2);
    const w = Math.max(1, Math.round(this.canvas.clientWidth * dpr));
    const h = Math.max(1, Math.round(this.canvas.clientHeight * dpr));
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
    }
  }

  /** Draws one frame seen through `camera` (an OrbitCamera). */
  render(camera) {
    const { gl } = this;
    this.resize();
    gl.viewport(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight);
    gl.clearColor(...this.background, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    const viewProj = camera.matrix(gl.drawingBufferWidth / gl.drawingBufferHeight);
    gl.frontFace(camera.mirror ? gl.CW : gl.CCW); // a mirrored projection reverses the winding

    const floor = this.floorProgram;
    gl.useProgram(floor.program);
    gl.uniformMatrix4fv(floor.uniforms.uViewProj, false, viewProj);
    gl.uniform3fv(floor.uniforms.uBackground, this.background);
    gl.uniform1f(floor.uniforms.uRadius, FLOOR_RADIUS);
    gl.bindVertexArray(this.floor);
    gl.drawArrays(gl.TRIANGLES, 0, FLOOR_SEGMENTS * 3);

    if (this.mesh) {
      const mesh = this.meshProgram;
      gl.useProgram(mesh.program);
      gl.uniformMatrix4fv(mesh.uniforms.uViewProj, false, viewProj);
      gl.uniform3fv(mesh.uniforms.uEye, camera.eye());
      gl.uniform1i(mesh.uniforms.uBaseColor, 0);
      if (this.gpu) {
        gl.activeTexture(gl.TEXTURE1);
        gl.bindTexture(gl.TEXTURE_2D, this.mesh.joints.tex);
        gl.uniform1i(mesh.uniforms.uJoints, 1);
      }
      gl.bindVertexArray(this.mesh.vao);
      gl.activeTexture(gl.TEXTURE0);
      for (const g of this.mesh.groups) {
        gl.bindTexture(gl.TEXTURE_2D, g.texture);
        gl.drawElements(gl.TRIANGLES, g.count, gl.UNSIGNED_INT, g.offset);
      }
    }
    gl.bindVertexArray(null);
  }
}
