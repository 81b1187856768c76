/**
 * fetch helpers for the zhestd JSON API (DESIGN.md §5). createApi(base)
 * binds them to one daemon: '/api/v1' on the pages it serves, or an
 * absolute URL for the embedded player on another origin. A 4xx or 5xx
 * answer becomes an ApiError carrying the server's {code, message, field};
 * a server that cannot be reached, one with code "offline" (status 0).
 * Motions are asked for in the binary form and decoded by motionbin.js;
 * a server that answers JSON instead is read as JSON.
 */
import { MOTION_BINARY, decodeMotion } from './motionbin.js';

export class ApiError extends Error {
  constructor(status, error) {
    super(error?.message || `HTTP ${status}`);
    this.status = status;
    this.code = error?.code;
    this.field = error?.field;
  }
}

const enc = encodeURIComponent;

/** @param {string|URL} base the API root, e.g. 'http://host:8080/api/v1' */
export function createApi(base) {
  const root = new URL(`${String(base).replace(/\/$/, '')}/`);
  async function call(path, { method = 'GET', body, token, accept = 'application/json' } = {}) {
    const headers = { Accept: accept };
    if (body !== undefined) headers['Content-Type'] = 'application/json';
    if (token) headers.Authorization = `Bearer ${token}`;
    const url = new URL(path, root); // 'signs?..' below the root, '/api/..' from its origin
    const res = await fetch(url, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) }).catch(
      (e) => {
        throw new ApiError(0, { code: 'offline', message: e.message });
      },
    );
    if (!res.ok) {
      const reply = await res.json().catch(() => null);
      // A proxy's 502 or 504 before a daemon that is down carries no error of ours.
      throw new ApiError(res.status, reply?.error || { code: res.status >= 500 ? 'unavailable' : undefined });
    }
    return res;
  }
  const json = async (path, opts) => {
    const res = await call(path, opts);
    return res.status === 204 ? null : res.json();
  };
  // A CORS-safelisted Accept: no preflight for the embed on another origin.
  const motion = async (path) => {
    const res = await call(path, { accept: `${MOTION_BINARY}, application/json;q=0.5` });
    const binary = (res.headers.get('content-type') || '').startsWith(MOTION_BINARY);
    return binary ? decodeMotion(await res.arrayBuffer()) : res.json();
  };
  const query = (params) => new URLSearchParams(Object.entries(params).filter(([, v]) => v !== undefined && v !== ''));

  return {
    health: () => json('health'),
    listAvatars: () => json('avatars').then((r) => r.avatars),
    getAvatar: (id) => json(`avatars/${enc(id)}`),
    /** The avatar's GLB as an ArrayBuffer; `url` as the avatar JSON gives it. */
    getModel: async (url) => (await call(url)).arrayBuffer(),
    getInventory: () => json('inventory'),
    /** Dictionary search: {total, limit, offset, signs}. */
    searchSigns: ({ q = '', limit = 50, offset = 0 } = {}) => json(`signs?${query({ q, limit, offset })}`),
    getSign: (id) => json(`signs/${enc(id)}`),
    getMotion: (id, avatar) => motion(`signs/${enc(id)}/motion?${query({ avatar })}`),
    /** The motion of a sentence: {signs: ids} or {text}, plus avatar, hand, speed... */
    getSequence: ({ signs, text, ...options }) =>
      motion(`sequence?${query({ signs: signs?.join(','), text, ...options })}`),
    synthesize: (body) => json('synthesize', { method: 'POST', body }),
    /** Creates (no id) or replaces sign `id`; needs a token. */
    saveSign: (entry, token, id) =>
      json(id ? `signs/${enc(id)}` : 'signs', { method: id ? 'PUT' : 'POST', body: entry, token }),
  };
}
