//! 2-D geometry in the meridional half-plane `(s, rho)` of a body of
//! revolution: distances to segments, with the closest point.

/// Closest point on segment `a`-`b` to `p`, with the parameter `t` in [0, 1].
#[inline]
pub(crate) fn closest_on_segment(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> ((f64, f64), f64) {
    let (ex, ey) = (b.0 - a.0, b.1 - a.1);
    let l2 = ex * ex + ey * ey;
    let t = if l2 > 0.0 {
        (((p.0 - a.0) * ex + (p.1 - a.1) * ey) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((a.0 + t * ex, a.1 + t * ey), t)
}

#[inline]
pub(crate) fn dist(p: (f64, f64), q: (f64, f64)) -> f64 {
    ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt()
}
