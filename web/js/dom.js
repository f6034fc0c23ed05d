// The few DOM helpers every view uses.

// The element with this id (null when there is none).
export const $ = (id) => document.getElementById(id);

// A new element: `attributes` set (`text` as its text), `children` appended.
export function el(tag, attributes = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) {
    if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  e.append(...children);
  return e;
}
