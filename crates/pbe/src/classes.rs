//! Size classes doubling in volume: class `k` holds the volumes from `v_0
//! 2^k` to `v_0 2^(k+1)` (of equal primaries of volume `v_0`, the
//! agglomerates of `2^k` to `2^(k+1) - 1` of them).

/// The class of the volume `v` against the smallest primary's `v0`: the
/// base-2 logarithm of their ratio, a hair (1e-9) up so that a whole
/// number of primaries lands in its own class despite rounding; 0 at and
/// below `v0`.
pub fn of(v: f64, v0: f64) -> usize {
    ((v / v0).log2() + 1e-9).floor().max(0.0) as usize
}

/// The volume-equivalent diameter bounds of class `k` (m) for primaries
/// of diameter `d0`: `d0 2^(k/3)` to `d0 2^((k+1)/3)`.
pub fn diameters(k: usize, d0: f64) -> (f64, f64) {
    (
        d0 * 2f64.powf(k as f64 / 3.0),
        d0 * 2f64.powf((k + 1) as f64 / 3.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_numbers_of_primaries_fall_in_their_classes() {
        let v0 = 1.4137e-8;
        for (n, k) in [
            (1, 0),
            (2, 1),
            (3, 1),
            (4, 2),
            (7, 2),
            (8, 3),
            (1023, 9),
            (1024, 10),
        ] {
            // Summed one primary at a time, as coalescence sums them.
            let v = (0..n).fold(0.0, |s, _| s + v0);
            assert_eq!(of(v, v0), k, "{n} primaries");
        }
    }
}
