// Sprung's service worker: keeps the page, its wasm and scripts, its stylesheet and the lessons in a
// cache, so that a reload with the network off still works (classroom Wi-Fi fails). Every URL is
// relative to this file, so the page works from any sub-path of a static host.
// Network first (a new build shows as soon as it is reachable), the cache when the network fails.
const CACHE = 'sprung-v1';
const CORE = ['./', './index.html', './boot.js', './patch.js', './sprung.js', './sprung_bg.wasm', './style.css', './template.py', './template.m', './lessons/index.json'];

self.addEventListener('install', (event) => {
  event.waitUntil((async () => {
    const cache = await caches.open(CACHE);
    await cache.addAll(CORE);
    // The lesson files named by the index.
    const index = await (await cache.match('./lessons/index.json')).json();
    await cache.addAll(index.map((name) => './lessons/' + name));
    await self.skipWaiting();
  })());
});

self.addEventListener('activate', (event) => {
  event.waitUntil((async () => {
    for (const key of await caches.keys()) if (key !== CACHE) await caches.delete(key);
    await self.clients.claim();
  })());
});

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET' || new URL(req.url).origin !== self.location.origin) return;
  event.respondWith((async () => {
    const cache = await caches.open(CACHE);
    try {
      const res = await fetch(req);
      if (res.ok) await cache.put(req, res.clone());
      return res;
    } catch (err) {
      const hit = await cache.match(req, { ignoreSearch: true });
      if (hit) return hit;
      throw err;
    }
  })());
});
