//! The contact chapter's worked numbers for the paper's particles
//! (d = 3 mm, 1500 kg/m3, G = 1e8 Pa, nu = 0.25, e = 0.8, mu = 0.1), as a
//! markdown table: the book includes this output, so no number is typed by
//! hand.
//!
//! `cargo run --release --example contact_worked_numbers`
//!
//! Takes well under a second on 2 cores.

use granflow_contact::{
    ContactModel, ContactSpec, DampingMapping, Hertz, MindlinNoSlip, NormalLaw, NormalShape,
    PairProperties, Sphere, TangentialLaw, WallMaterial, achieved_restitution, beta,
    damping_coefficient, hertz_impact, rayleigh_time_step,
};

fn main() -> Result<(), granflow_contact::ContactError> {
    let mat = granflow_contact::paper::material();
    let p = Sphere::new(1.5e-3, 1500.0, mat)?;
    let e = 0.8;
    let tsuji = damping_coefficient(NormalShape::Hertz, e, DampingMapping::Tsuji)?;
    let clamp = ContactModel::new(ContactSpec::hertz_mindlin(e, 0.1))?.damping_coefficient();
    println!("| quantity | formula | particle-particle | particle-wall (rigid) |");
    println!("|---|---|---|---|");
    let pp = PairProperties::particle_particle(&p, &p);
    let pw = PairProperties::particle_wall(&p, &WallMaterial::Rigid);
    let row = |name: &str, formula: &str, f: &dyn Fn(&PairProperties) -> f64| {
        println!("| {name} | {formula} | {:.4e} | {:.4e} |", f(&pp), f(&pw));
    };
    row("E (Pa)", "\\\\(2G(1+\\nu)\\\\)", &|_| mat.youngs_modulus());
    row("m (kg)", "\\\\(\\tfrac43\\pi R^3\\rho\\\\)", &|_| p.mass());
    row("R* (m)", "\\\\(R_aR_b/(R_a+R_b)\\\\)", &|q| q.r_eff);
    row("m* (kg)", "\\\\(m_am_b/(m_a+m_b)\\\\)", &|q| q.m_eff);
    row("E* (Pa)", "\\\\([\\sum(1-\\nu^2)/E]^{-1}\\\\)", &|q| {
        q.e_eff
    });
    row("G* (Pa)", "\\\\([\\sum(2-\\nu)/G]^{-1}\\\\)", &|q| q.g_eff);
    row("k_n (N/m^1.5)", "\\\\(\\tfrac43E^*\\sqrt{R^*}\\\\)", &|q| {
        4.0 / 3.0 * q.e_eff * q.r_eff.sqrt()
    });
    let imp = |q: &PairProperties, v: f64| hertz_impact(q, v).expect("v > 0");
    row(
        "t_c at 1 m/s (s)",
        "\\\\(2.868(m^{*2}/(R^*E^{*2}v))^{1/5}\\\\)",
        &|q| imp(q, 1.0).duration,
    );
    row(
        "delta_max at 1 m/s (m)",
        "\\\\((15m^*v^2/(16E^*\\sqrt{R^*}))^{2/5}\\\\)",
        &|q| imp(q, 1.0).max_overlap,
    );
    row("delta_max at 11 m/s (m)", "same, v = 11 m/s", &|q| {
        imp(q, 11.0).max_overlap
    });
    row("delta_max / d at 11 m/s", "", &|q| {
        imp(q, 11.0).max_overlap / 3.0e-3
    });
    row(
        "F_max at 11 m/s (N)",
        "\\\\(k_n\\delta_{max}^{3/2}\\\\)",
        &|q| imp(q, 11.0).peak_force,
    );
    row("t_c at 11 m/s (s)", "", &|q| imp(q, 11.0).duration);
    row(
        "S_n at delta_max(1 m/s) (N/m)",
        "\\\\(2E^*\\sqrt{R^*\\delta}\\\\)",
        &|q| Hertz.elastic(q, imp(q, 1.0).max_overlap).stiffness,
    );
    row(
        "S_t at delta_max(1 m/s) (N/m)",
        "\\\\(8G^*\\sqrt{R^*\\delta}\\\\)",
        &|q| MindlinNoSlip.stiffness(q, imp(q, 1.0).max_overlap),
    );
    row(
        "gamma_n at delta_max(1 m/s) (kg/s)",
        "\\\\(c_d\\sqrt{m^*S_n}\\\\), no-attraction c_d",
        &|q| clamp * (q.m_eff * Hertz.elastic(q, imp(q, 1.0).max_overlap).stiffness).sqrt(),
    );
    row(
        "Rayleigh step (s)",
        "\\\\(\\pi R\\sqrt{\\rho/G}/(0.1631\\nu+0.8766)\\\\)",
        &|_| rayleigh_time_step(&p),
    );
    row("paper dt / Rayleigh step", "2e-6 s", &|_| {
        2.0e-6 / rayleigh_time_step(&p)
    });
    row("steps per contact at 11 m/s, dt = 2e-6 s", "", &|q| {
        imp(q, 11.0).duration / 2.0e-6
    });
    println!();
    println!("| damping, e = {e} | value |");
    println!("|---|---|");
    println!("| beta = ln e / sqrt(ln^2 e + pi^2) | {:.6} |", beta(e));
    println!("| c_d, Tsuji mapping = -2 sqrt(5/6) beta | {tsuji:.6} |");
    println!(
        "| e achieved by the Tsuji c_d, attraction allowed (continuous time) | {:.9} |",
        achieved_restitution(NormalShape::Hertz, tsuji, false)
    );
    println!(
        "| e achieved by the Tsuji c_d, no attraction (continuous time) | {:.9} |",
        achieved_restitution(NormalShape::Hertz, tsuji, true)
    );
    println!("| c_d, no-attraction mapping | {clamp:.6} |");
    println!(
        "| e achieved by the no-attraction c_d, no attraction (continuous time) | {:.9} |",
        achieved_restitution(NormalShape::Hertz, clamp, true)
    );
    println!();
    println!("| requested e | c_d Tsuji | e with clamp, Tsuji c_d | c_d no-attraction | ratio |");
    println!("|---|---|---|---|---|");
    for e in [0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.9, 0.99] {
        let t = damping_coefficient(NormalShape::Hertz, e, DampingMapping::Tsuji)?;
        let c = damping_coefficient(NormalShape::Hertz, e, DampingMapping::NoAttraction)?;
        println!(
            "| {e} | {t:.5} | {:.5} | {c:.5} | {:.4} |",
            achieved_restitution(NormalShape::Hertz, t, true),
            c / t
        );
    }
    Ok(())
}
