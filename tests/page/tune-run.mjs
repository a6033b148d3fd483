// One Tune PID run on a page already loaded and warm (check.mjs --measure and tune-frames.mjs):
// clicks Tune PID, waits for the tuned gains in the controls and then for their update, and returns
// - gains_ms: from the click to the tuned gains in the controls; wall_ms: to the end of their update;
// - tick_max_ms: the longest frame of the page's own work (`data-tick-max-ms` of #tune-progress: the
//   tuner's frames, then those that load and update the tuned gains); follow_up_ms: the frames after
//   the tuner's last slice (`data-follow-up-ms`);
// - worst_frame_ms: the longest interval between two animation frames (which also holds the browser's
//   own style, layout and paint), the frame it ended (worst_frame_at) and the intervals over 20 ms;
// - the tuned update's compute and draw (#status), Kp before and after, and whether it finished.
export async function tuneOnce(page) {
  return page.evaluate(async () => {
    const p = document.querySelector('#tune-progress');
    const st = document.querySelector('#status');
    const kp = () => document.querySelector('input[name="pid.body.kp"][data-role=number]')?.value;
    const before = kp();
    const t0 = performance.now();
    const gaps = [];
    let frames = 0, last = t0, started = false;
    const frame = async () => {
      await new Promise((r) => requestAnimationFrame(r));
      const now = performance.now();
      gaps.push([now - last, frames, p.dataset.progress ?? '']);
      last = now;
      frames++;
    };
    document.querySelector('#tune-pid').click();
    while (frames < 2000) {
      await frame();
      const progress = p.dataset.progress ?? '';
      if (progress !== '') started = true;
      if (started && progress === '' && kp() !== before) break;
    }
    const gains_ms = performance.now() - t0;
    const tuned_frames = frames;
    // The frame that loads the tuned gains is followed by their update and draw.
    const updates = Number(st.dataset.updates);
    for (let k = 0; k < 60 && Number(st.dataset.updates) === updates; k++) await frame();
    const wall_ms = performance.now() - t0;
    const worst = gaps.reduce((a, b) => (b[0] > a[0] ? b : a), [0, 0, '']);
    const over = gaps.filter((g) => g[0] > 20).map((g) => `${g[0].toFixed(0)}@${g[1]}${g[2] === '' ? '' : 't'}`);
    return {
      gains_ms, wall_ms, frames: tuned_frames,
      tick_max_ms: Number(p.dataset.tickMaxMs), follow_up_ms: (p.dataset.followUpMs ?? '').trim(),
      worst_frame_ms: worst[0], worst_frame_at: `frame ${worst[1]}${worst[2] === '' ? '' : ', tuning'}`, over_20_ms: over,
      update_compute_ms: Number(st.dataset.computeMs), update_draw_ms: Number(st.dataset.drawMs),
      kp_before: before, kp_after: kp(), finished: started && kp() !== before,
    };
  });
}
