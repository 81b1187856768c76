/**
 * /embed.html, the iframe player: its query string gives <zhest-avatar> the
 * same options as the element's attributes (?signs=12,34 or ?text=...,
 * &autoplay=1&controls=1&speed=1&loop=1&view=&mirror=1&hand=&avatar=&lang=&render=),
 * filling the page's <main>.
 */
import '../embed/zhest-avatar.js';

const FLAGS = ['autoplay', 'controls', 'loop', 'mirror'];
const VALUES = ['signs', 'text', 'speed', 'view', 'hand', 'avatar', 'lang', 'render'];

const q = new URLSearchParams(location.search);

// What the player asks for first, asked for now: the fetches run while its
// modules are still being compiled, and the player's own fetch() of each URL
// takes the preloaded answer.
const avatar = encodeURIComponent(q.get('avatar') || 'default');
for (const url of ['avatars', `avatars/${avatar}`, `avatars/${avatar}/model.glb`, 'signs?limit=1&offset=0']) {
  const link = Object.assign(document.createElement('link'), { rel: 'preload', as: 'fetch', href: `api/v1/${url}` });
  link.crossOrigin = 'anonymous';
  document.head.append(link);
}
const el = document.createElement('zhest-avatar'); // attributes first: connecting starts it
for (const name of VALUES) if (q.get(name)) el.setAttribute(name, q.get(name));
for (const name of FLAGS) if (q.has(name) && q.get(name) !== '0' && q.get(name) !== 'false') el.setAttribute(name, '');
if (q.get('lang')) document.documentElement.lang = q.get('lang');
document.querySelector('main').append(el);
