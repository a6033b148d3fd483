// Loads the wasm app. Kept in its own file (not inline) so the page's Content-Security-Policy can
// forbid every inline script.
import init from './sprung.js';

await init({ module_or_path: new URL('./sprung_bg.wasm', import.meta.url) });
