//! `simplify_into`: a polyline in device pixels less the vertices that change nothing. Checked
//! against an exact rasteriser written here: the simplified line covers exactly the same pixels.

use std::collections::BTreeSet;

use sprung::present::charts::simplify_into;

/// The pixels of a polyline: per segment, for each step along its major axis, the lattice point
/// nearest the exact line (halves rounded up), in exact integer arithmetic.
fn pixels(path: &[(i32, i32)]) -> BTreeSet<(i64, i64)> {
    let mut set = BTreeSet::new();
    let round = |n: i128, d: i128| -> i128 {
        // round(n / d), halves up, for d > 0.
        (2 * n + d).div_euclid(2 * d)
    };
    if let Some(&(x, y)) = path.first() {
        set.insert((i64::from(x), i64::from(y)));
    }
    for w in path.windows(2) {
        let (a, b) = (
            (i128::from(w[0].0), i128::from(w[0].1)),
            (i128::from(w[1].0), i128::from(w[1].1)),
        );
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        if dx == 0 && dy == 0 {
            continue;
        }
        if dx.abs() >= dy.abs() {
            let (d, s) = (dx.abs(), dx.signum());
            for k in 0..=d {
                let x = a.0 + s * k;
                // y(x) = a.y + dy·(x − a.x)/dx, as a fraction over |dx|.
                let num = a.1 * d + dy * (x - a.0) * s;
                set.insert((x as i64, round(num, d) as i64));
            }
        } else {
            let (d, s) = (dy.abs(), dy.signum());
            for k in 0..=d {
                let y = a.1 + s * k;
                let num = a.0 * d + dx * (y - a.1) * s;
                set.insert((round(num, d) as i64, y as i64));
            }
        }
    }
    set
}

fn simplified(path: &[(i32, i32)]) -> Vec<(i32, i32)> {
    let mut out = vec![(7, 7)];
    simplify_into(path.iter().copied(), &mut out);
    out
}

/// A random walk in small steps, with still steps (repeated vertices), long straight runs and
/// turns back.
fn walk(seed: u64, n: usize) -> Vec<(i32, i32)> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut next = move |m: u64| {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s % m) as i32
    };
    let mut p = (next(50), next(50));
    let mut out = vec![p];
    while out.len() < n {
        let (dx, dy) = (next(7) - 3, next(7) - 3);
        for _ in 0..1 + next(6) {
            p = (p.0 + dx, p.1 + dy);
            out.push(p);
        }
    }
    out
}

#[test]
fn the_simplified_line_covers_the_same_pixels() {
    for seed in 1..400 {
        let path = walk(seed, 5 + (seed as usize * 7) % 300);
        let s = simplified(&path);
        assert_eq!(pixels(&s), pixels(&path), "seed {seed}");
        assert_eq!(
            s.first(),
            path.first(),
            "seed {seed}: the first vertex is kept"
        );
        assert_eq!(
            s.last(),
            path.last(),
            "seed {seed}: the last vertex is kept"
        );
        // Nothing left that could go: no repeats, no vertex straight on between its neighbours.
        for w in s.windows(2) {
            assert_ne!(w[0], w[1], "seed {seed}: a repeated vertex");
        }
        for w in s.windows(3) {
            let (u, v) = (
                (w[1].0 - w[0].0, w[1].1 - w[0].1),
                (w[2].0 - w[1].0, w[2].1 - w[1].1),
            );
            assert!(
                u.0 * v.1 != u.1 * v.0 || u.0 * v.0 + u.1 * v.1 < 0,
                "seed {seed}: {w:?} goes straight on"
            );
        }
    }
}

#[test]
fn flat_and_straight_runs_become_one_segment_and_peaks_stay() {
    let flat: Vec<(i32, i32)> = (0..1000).map(|x| (x / 3, 40)).collect();
    assert_eq!(simplified(&flat), vec![(0, 40), (333, 40)]);
    let ramp: Vec<(i32, i32)> = (0..500).map(|k| (k, 2 * k)).collect();
    assert_eq!(simplified(&ramp), vec![(0, 0), (499, 998)]);
    // A pixel column's first, lowest, highest and last: the line turns back at each extreme.
    let column = [(5, 10), (5, 0), (5, 20), (5, 12), (6, 12)];
    assert_eq!(simplified(&column), column.to_vec());
    assert_eq!(simplified(&[]), Vec::<(i32, i32)>::new());
    assert_eq!(simplified(&[(3, 4), (3, 4), (3, 4)]), vec![(3, 4)]);
}

#[test]
fn extreme_coordinates_do_not_overflow() {
    let m = (i32::MIN, i32::MAX);
    let path = [
        (m.0, m.0),
        (0, 0),
        (m.1, m.1),
        (m.1, m.0),
        (m.0, m.1),
        (0, 0),
    ];
    let s = simplified(&path);
    assert_eq!(s.first(), path.first());
    assert_eq!(s.last(), path.last());
    assert!(s.len() >= 4, "{s:?}");
}
