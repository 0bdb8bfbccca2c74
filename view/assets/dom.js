// The page's elements: found by id, and the badges in its header.
export const byId = (id) => document.getElementById(id);

export function setBadge(el, text, kind) {
  el.textContent = text;
  el.className = "badge" + (kind ? " " + kind : "");
}
