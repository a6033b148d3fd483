// Sprung's one DOM helper in JavaScript: the figures panels' patches, applied in one call from the
// wasm (src/web/figures.rs), so that each DOM call does not also cross the wasm boundary and decode
// its strings apart. www/boot.js imports this module; the wasm-bindgen tests import it too
// (tests/browser/mod.rs), so that they run the page's own patches.
//
// `ops` and `text` are as src/present/markup_patch.rs `encode` writes them. Per patch: its kind (0
// inner markup, 1 outer markup, 2 attribute, 3 text), its path's length and element indices under
// `root`, a text's node index, and the UTF-16 length of each of its strings, which `text` holds end
// to end. False if a path leads nowhere or a text patch finds no text node: the wasm then sets the
// whole panel.
globalThis.sprungPatch = (root, ops, text) => {
  let i = 0;
  let at = 0;
  const next = () => text.slice(at, (at += ops[i++]));
  while (i < ops.length) {
    const kind = ops[i++];
    let e = root;
    for (let n = ops[i++]; n > 0; n--) {
      e = e.children[ops[i++]];
      if (!e) return false;
    }
    if (kind === 0) e.innerHTML = next();
    else if (kind === 1) e.outerHTML = next();
    else if (kind === 2) e.setAttribute(next(), next());
    else {
      const node = e.childNodes[ops[i++]];
      if (!node || node.nodeType !== Node.TEXT_NODE) return false;
      node.nodeValue = next();
    }
  }
  return true;
};

// Whether `sprungPatch` is defined (the wasm-bindgen tests call it to load this module).
export const installed = () => typeof globalThis.sprungPatch === 'function';
