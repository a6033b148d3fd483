// Loads the wasm app. Kept in its own file (not inline) so the page's Content-Security-Policy can
// forbid every inline script. Every URL is relative, so the page works from any sub-path.
import init from './sprung.js';
// The figures' patches, applied in one call from the wasm.
import './patch.js';

// The service worker (www/sw.js) caches the page, the wasm and the lessons for offline use.
if ('serviceWorker' in navigator && location.protocol !== 'file:') {
  navigator.serviceWorker.register('./sw.js').catch(() => {});
}

await init({ module_or_path: new URL('./sprung_bg.wasm', import.meta.url) });
