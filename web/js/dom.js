// The few DOM helpers every view uses.

// The element with this id (null when there is none).
export const $ = (id) => document.getElementById(id);
