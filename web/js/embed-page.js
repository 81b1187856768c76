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
const el = document.createElement('zhest-avatar'); // attributes first: connecting starts it
for (const name of VALUES) if (q.get(name)) el.setAttribute(name, q.get(name));
for (const name of FLAGS) if (q.has(name) && q.get(name) !== '0' && q.get(name) !== 'false') el.setAttribute(name, '');
if (q.get('lang')) document.documentElement.lang = q.get('lang');
document.querySelector('main').append(el);
