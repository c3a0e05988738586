//! The simulation against Smoluchowski's solution for a constant kernel
//! (`N = N_0 / (1 + tau)`, singles `N_0 / (1 + tau)^2`, `tau = beta N_0
//! t / 2`), the primaries conserved to the last one, and the same events
//! for a seed.

use granflow_pbe::{Kernel, PbeError, Population};
use proptest::prelude::*;

/// 40,000 singles: the fluctuation of N is about `sqrt(N)`, 0.7-1 % at
/// the times compared, and the finite-N correction of the pair count
/// `N (N - 1) / 2` 1/N; tolerance 3 % (measured below 1 % for the seed).
#[test]
fn constant_kernel_follows_smoluchowski() {
    let n0 = 40_000usize;
    let beta = 2.0 / n0 as f64;
    let kernel = Kernel::constant(1, beta).unwrap();
    let mut pop = Population::new(vec![1.0; n0], 1.0, 3).unwrap();
    for tau in [0.5, 1.0, 3.0, 9.0] {
        pop.run(&kernel, tau);
        let n = pop.len() as f64;
        let want = n0 as f64 / (1.0 + tau);
        assert!(
            (n - want).abs() < 0.03 * want,
            "tau {tau}: {n} against {want}"
        );
        let singles = pop.volumes().iter().filter(|&&v| v == 1.0).count() as f64;
        let want1 = n0 as f64 / (1.0 + tau).powi(2);
        assert!(
            (singles - want1).abs() < 0.03 * want1 + 3.0 * want1.sqrt(),
            "tau {tau}: {singles} singles against {want1}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    /// Every event keeps the primaries: the volumes are whole numbers of
    /// unit primaries summing to the start's exactly; the same seed gives
    /// the same volumes.
    #[test]
    fn primaries_are_conserved_and_runs_repeat(
        n in 2usize..400, seed in 0u64..1000, t in 0.0f64..5.0, beta in 0.0f64..0.02,
    ) {
        let k = Kernel::constant(1, beta).unwrap();
        let mut a = Population::new(vec![1.0; n], 1.0, seed).unwrap();
        let mut b = Population::new(vec![1.0; n], 1.0, seed).unwrap();
        a.run(&k, t);
        b.run(&k, t);
        prop_assert_eq!(a.total_volume(), n as f64);
        prop_assert!(a.volumes().iter().all(|v| v.fract() == 0.0));
        prop_assert_eq!(a.volumes(), b.volumes());
        prop_assert_eq!(a.len() as u64 + a.events(), n as u64);
    }
}

#[test]
fn bad_input_is_refused_by_name() {
    let e = Population::new(vec![1.0, -1.0], 1.0, 1).unwrap_err();
    assert!(matches!(
        e,
        PbeError::InvalidParameter {
            name: "volumes",
            ..
        }
    ));
    let e = Population::new(vec![1.0], 0.0, 1).unwrap_err();
    assert!(e.to_string().contains("v0"));
}
