/**
 * The sign editor's form, built from GET /api/v1/inventory. Every control
 * that carries data names its field by data-path, in the API's own path
 * syntax (fieldpath.js), so reading the form, filling it from a sign and
 * putting the server's error beside the control it names are all one
 * generic walk. Empty optional controls and disabled groups are left out.
 */
import { errorText } from './errors.js';
import { flatten, parentPath, setPath } from './fieldpath.js';
import { getLang, t } from './i18n.js';

const HAND_FINGERS = ['index', 'middle', 'ring', 'little'];
let uid = 0;

function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'dataset') Object.assign(node.dataset, v);
    else if (v !== false && v !== undefined) node.setAttribute(k, v === true ? '' : v);
  }
  node.append(...children);
  return node;
}

/** A labelled control with a slot for its error message. */
function field(label, control) {
  control.id ||= `f${++uid}`;
  const error = el('span', { class: 'error', id: `${control.id}-err` });
  const kind = control.type === 'checkbox' ? 'field check' : 'field';
  return el('div', { class: kind }, el('label', { for: control.id }, label), control, error);
}

const label = (member) => (getLang() === 'en' ? member.en : member.uk);

/** A select of inventory members; optional ones start with an empty "—". */
function select(path, members, { optional = false, type, extra = [] } = {}) {
  const options = [...(optional ? [{ id: '', text: t('editor.none') }] : []), ...extra, ...members.map((m) => ({ id: m.id, text: label(m) }))];
  return el('select', { dataset: { path, ...(type ? { type } : {}) } }, ...options.map((o) => el('option', { value: o.id }, o.text ?? o.id)));
}

const number = (path, { min, max, step }) =>
  el('input', { type: 'number', min, max, step, dataset: { path, type: 'number' } });

/** The fields of one hand, under `p` (…dominant or …other). */
function handFields(p, inv) {
  const s = inv.sets;
  const shape = select(`${p}.handshape`, inv.handshapes, { extra: [{ id: '', text: t('editor.explicit') }] });
  shape.classList.add('handshape');
  const explicit = el(
    'fieldset',
    { class: 'explicit' },
    el('legend', {}, t('editor.explicit')),
    ...HAND_FINGERS.map((f) =>
      field(t('editor.finger', { name: label(s.fingers.find((m) => m.id === f) || { uk: f, en: f }) }), select(`${p}.handshape.fingers.${f}`, s.finger_states, { optional: true })),
    ),
    field(t('editor.mutual'), select(`${p}.handshape.mutual`, s.mutual_positions, { optional: true })),
    field(t('editor.thumb'), select(`${p}.handshape.thumb`, s.thumb_positions, { optional: true })),
  );
  return [
    field(t('editor.handshape'), shape),
    explicit,
    field(t('editor.palm'), select(`${p}.palm`, s.palm_orientations)),
    field(t('editor.fingers'), select(`${p}.fingers`, s.finger_directions)),
    field(t('editor.level'), select(`${p}.location.level`, s.location_levels)),
    field(t('editor.side'), select(`${p}.location.side`, s.location_sides)),
    field(t('editor.contact'), el('input', { type: 'checkbox', dataset: { path: `${p}.location.contact` } })),
    field(t('editor.distance'), number(`${p}.distance`, { min: 0, max: 1, step: 0.01 })),
  ];
}

/** Phase i's fieldset: both hands, relations, movement, face, head, hold. */
function phaseFieldset(i, inv, onRemove) {
  const s = inv.sets;
  const p = `description.phases[${i}]`;
  const remove = el('button', { type: 'button', class: 'remove' }, t('editor.removePhase', { n: i + 1 }));
  remove.addEventListener('click', () => onRemove(i));
  const otherToggle = el('input', { type: 'checkbox', class: 'other-toggle' });
  return el(
    'fieldset',
    { class: 'phase', dataset: { path: p } },
    el('legend', {}, t('editor.phase', { n: i + 1 })),
    remove,
    el('fieldset', { class: 'hand' }, el('legend', {}, t('editor.dominant')), ...handFields(`${p}.dominant`, inv)),
    field(t('editor.otherOwn'), otherToggle),
    el('fieldset', { class: 'hand other' }, el('legend', {}, t('editor.other')), ...handFields(`${p}.other`, inv)),
    field(t('editor.relation'), select(`${p}.relation`, s.palm_relations, { optional: true })),
    field(t('editor.fingerRelation'), select(`${p}.finger_relation`, s.finger_relations, { optional: true })),
    el(
      'fieldset',
      { class: 'movement' },
      el('legend', {}, t('editor.movement')),
      field(t('editor.direction'), select(`${p}.movement.direction`, s.movement_directions, { optional: true })),
      field(t('editor.path'), select(`${p}.movement.path`, s.movement_paths, { optional: true })),
      field(t('editor.wrist'), select(`${p}.movement.wrist`, s.wrist_movements, { optional: true })),
      field(t('editor.size'), number(`${p}.movement.size`, { min: 0.02, max: 0.5, step: 0.01 })),
      field(t('editor.repeat'), number(`${p}.movement.repeat`, { min: 1, max: 6, step: 1 })),
      field(t('editor.speed'), select(`${p}.movement.speed`, s.movement_speeds, { optional: true })),
    ),
    el(
      'fieldset',
      { class: 'face' },
      el('legend', {}, t('editor.face')),
      field(t('editor.brows'), select(`${p}.face.brows`, s.brows, { optional: true })),
      field(t('editor.eyes'), select(`${p}.face.eyes`, s.eyes, { optional: true })),
      field(t('editor.mouth'), select(`${p}.face.mouth`, s.mouth, { optional: true })),
      field(t('editor.head'), select(`${p}.head`, s.head_movements, { optional: true })),
      field(t('editor.hold'), number(`${p}.hold`, { min: 0, max: 2, step: 0.05 })),
    ),
  );
}

/** Enables the explicit-handshape and other-hand groups only when they are chosen. */
export function syncGroups(form) {
  for (const shape of form.querySelectorAll('select.handshape')) {
    shape.closest('fieldset.hand').querySelector('fieldset.explicit').disabled = shape.value !== '';
  }
  for (const phase of form.querySelectorAll('fieldset.phase')) {
    phase.querySelector('fieldset.other').disabled = !phase.querySelector('.other-toggle').checked;
  }
}

/** Rebuilds the phases in `container` for `count` phases. */
export function renderPhases(container, count, inv, onRemove) {
  container.replaceChildren(...Array.from({ length: count }, (_, i) => phaseFieldset(i, inv, onRemove)));
  for (const b of container.querySelectorAll('button.remove')) b.disabled = count === 1;
}

function valueOf(control) {
  if (control.type === 'checkbox') return control.checked;
  const v = control.value.trim();
  if (v === '') return undefined;
  if (control.dataset.type === 'number') return Number(v);
  if (control.dataset.type === 'list') return v.split(',').map((w) => w.trim()).filter(Boolean);
  return v;
}

/** The entry {gloss, words, kind, provenance, verified, description} the form describes. */
export function readForm(form) {
  const entry = {};
  for (const control of form.querySelectorAll('[data-path]:not(fieldset)')) {
    if (control.matches(':disabled')) continue;
    const v = valueOf(control);
    if (v !== undefined) setPath(entry, control.dataset.path, v);
  }
  return entry;
}

/** Sets every control from `entry` (phases must already be rendered); unnamed controls go back to their default. */
export function fillForm(form, entry) {
  const values = flatten(entry);
  for (const control of form.querySelectorAll('[data-path]:not(fieldset)')) {
    const v = values.get(control.dataset.path);
    if (control.type === 'checkbox') control.checked = v === true;
    else if (Array.isArray(v)) control.value = v.join(', ');
    else if (v !== undefined && v !== null) control.value = String(v);
    else control.value = control.tagName === 'SELECT' && !control.querySelector('option[value=""]') ? control.options[0].value : '';
  }
  for (const shape of form.querySelectorAll('select.handshape')) {
    if (values.has(`${shape.dataset.path}.mutual`) || values.has(`${shape.dataset.path}.thumb`) || [...values.keys()].some((k) => k.startsWith(`${shape.dataset.path}.fingers`))) shape.value = '';
  }
  entry.description?.phases?.forEach((phase, i) => {
    const toggle = form.querySelectorAll('fieldset.phase')[i]?.querySelector('.other-toggle');
    if (toggle) toggle.checked = phase.other !== undefined;
  });
  syncGroups(form);
}

/** Unmarks the control or group `node` whose message is `error`. */
function unmark(node, error) {
  error.textContent = '';
  delete error.dataset.source;
  error.mark = null;
  if (!node) return;
  node.removeAttribute('aria-invalid');
  if (node.dataset.hint) node.setAttribute('aria-describedby', node.dataset.hint); // the hint it had before
  else node.removeAttribute('aria-describedby');
}

/** Removes the error marks that `source` ('preview' or 'save') made, or every one without it. */
export function clearErrors(form, source) {
  for (const error of form.querySelectorAll('.error')) {
    if (source && error.dataset.source !== source) continue;
    unmark(form.querySelector(`[aria-describedby~="${error.id}"]`), error);
  }
}

/** Removes the error mark of `control`, the field that just changed. */
export function clearFieldError(form, control) {
  const error = control.id && document.getElementById(`${control.id}-err`);
  if (error && form.contains(error)) unmark(control, error);
}

/** The errors shown, as {path, e, source} to show again after the form is rebuilt. */
export function errorMarks(form) {
  return [...form.querySelectorAll('.error')].map((error) => error.mark).filter(Boolean);
}

/**
 * Puts API error `e`, worded, beside the control `path` names, or the
 * nearest one above it (a phase, the form); marks it aria-invalid and
 * describes it by the message, which stays until that field changes or
 * `source` ('preview' or 'save') clears its own. Returns the control marked, or null.
 */
export function showError(form, path, e, source) {
  for (let p = path || ''; ; p = parentPath(p)) {
    const control = p && [...form.querySelectorAll('[data-path]:not(fieldset)')].find((c) => c.dataset.path === p && !c.matches(':disabled'));
    const group = p && form.querySelector(`fieldset[data-path="${p}"]`);
    const target = control || (group && group.querySelector('select, input'));
    if (target || !p) {
      const node = target || form.querySelector('[data-general]');
      const error = target ? document.getElementById(`${target.id}-err`) : form.querySelector('.general-error');
      error.textContent = errorText(e);
      error.dataset.source = source;
      error.mark = { path, e, source };
      node.dataset.hint ??= node.getAttribute('aria-describedby') || '';
      node.setAttribute('aria-invalid', 'true');
      node.setAttribute('aria-describedby', [error.id, node.dataset.hint].filter(Boolean).join(' '));
      return target;
    }
  }
}
