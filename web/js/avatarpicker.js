/**
 * The dictionary's avatar picker: a <select> of the avatars GET
 * /api/v1/avatars lists, by name, with `current` chosen.
 */

/** Fills `select` with `avatars` ({id, name}); an id the list lacks (a link's typo) leaves none chosen. */
export function renderAvatars(select, avatars, current) {
  select.replaceChildren(...avatars.map((a) => new Option(a.name || a.id, a.id, false, a.id === current)));
  if (!avatars.some((a) => a.id === current)) select.selectedIndex = -1;
}
