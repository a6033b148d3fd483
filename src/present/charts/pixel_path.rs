//! A polyline in device pixels with the vertices that change nothing left out, for a backend that
//! pays per vertex (the canvas: one call into the browser each). A decimated series keeps up to four
//! points per pixel column, and where the signal is flat or straight most of them land on one line.
//!
//! A vertex is left out when it repeats the one before (the canvas prunes zero-length segments before
//! stroking anyway), or when it lies on the straight segment between its neighbours, strictly between
//! them: the line is the same set of points, and a join between two segments going on in one
//! direction adds nothing. A vertex where the line turns back (a peak drawn up and down one pixel
//! column) is always kept, so every extreme is drawn.

/// Appends the vertices of `points` to `out` (cleared first), less the ones that change nothing.
pub fn simplify_into(points: impl IntoIterator<Item = (i32, i32)>, out: &mut Vec<(i32, i32)>) {
    out.clear();
    for p in points {
        let n = out.len();
        if n >= 1 && out[n - 1] == p {
            continue;
        }
        if n >= 2 && goes_straight_on(out[n - 2], out[n - 1], p) {
            out[n - 1] = p;
            continue;
        }
        out.push(p);
    }
}

/// Whether `b` lies on the segment from `a` to `c`, strictly between them (`a ≠ b ≠ c`); false if
/// the arithmetic would overflow (the vertex is then kept).
fn goes_straight_on(a: (i32, i32), b: (i32, i32), c: (i32, i32)) -> bool {
    let (ux, uy) = (
        i64::from(b.0) - i64::from(a.0),
        i64::from(b.1) - i64::from(a.1),
    );
    let (vx, vy) = (
        i64::from(c.0) - i64::from(b.0),
        i64::from(c.1) - i64::from(b.1),
    );
    match (
        ux.checked_mul(vy),
        uy.checked_mul(vx),
        ux.checked_mul(vx),
        uy.checked_mul(vy),
    ) {
        (Some(p), Some(q), Some(r), Some(s)) => p == q && r.checked_add(s).is_some_and(|d| d > 0),
        _ => false,
    }
}
