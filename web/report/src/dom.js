// Small DOM helpers shared by the run and benchmark pages.
export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v;
    else if (k === "style") e.style.cssText = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) if (c !== null && c !== undefined) e.append(c instanceof Node ? c : String(c));
  return e;
}

export function section(parent, title, note) {
  const s = el("section", {}, el("h2", {}, title), note ? el("p", { class: "note" }, note) : null);
  parent.append(s);
  return s;
}

// "–" for a missing value (JSON null: not measured, or not finite).
export function fmt(x, digits = 3) {
  return x === null || x === undefined || Number.isNaN(x) ? "–" : typeof x === "number" ? x.toFixed(digits) : String(x);
}

export function table(headers, rows) {
  return el(
    "table",
    { class: "data" },
    el("thead", {}, el("tr", {}, ...headers.map((h) => el("th", {}, h)))),
    el("tbody", {}, ...rows.map((r) => el("tr", {}, ...r.map((c) => el("td", {}, c))))),
  );
}
