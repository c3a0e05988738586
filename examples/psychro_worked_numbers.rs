//! The psychrometrics chapter's worked numbers: the paper's 75 deg C air
//! (W = 0.005 assumed for the inlet), its 3 mm particles, its film
//! (0.1 mm) and spray rate (5e-5 kg/s), as markdown tables.
//!
//! `cargo run --release --example psychro_worked_numbers`
//!
//! Takes well under a second on 2 cores.

use granflow_psychro::properties as props;
use granflow_psychro::*;

fn main() -> Result<(), PsychroError> {
    let (t, w, p) = (348.15, 0.005, 101_325.0);
    let air = Psychrometrics::new(p)?;
    println!("| quantity at 75 deg C, W = 0.005, 1 atm | value |");
    println!("|---|---|");
    let row = |name: &str, v: f64| println!("| {name} | {v:.6e} |");
    row(
        "p_ws, ASHRAE/Hyland-Wexler (Pa)",
        air.saturation_pressure(t)?,
    );
    row(
        "p_ws, IAPWS-IF97 (Pa)",
        SaturationCurve::Iapws97.pressure(t)?,
    );
    // Magnus is valid to 60 deg C only (an error at 75 deg C).
    row(
        "p_ws at 60 deg C, Magnus / ASHRAE - 1",
        SaturationCurve::Magnus.pressure(333.15)? / air.saturation_pressure(333.15)? - 1.0,
    );
    row(
        "W_s = 0.621945 p_ws / (p - p_ws)",
        air.saturation_humidity_ratio(t)?,
    );
    row("p_w = p W / (0.621945 + W) (Pa)", air.vapour_pressure(w)?);
    row("relative humidity", air.relative_humidity(t, w)?);
    row("dew point (deg C)", air.dew_point(w)? - 273.15);
    row(
        "wet bulb, ASHRAE Eq. 35 (deg C)",
        air.wet_bulb(t, w)? - 273.15,
    );
    row(
        "h = 1006 t + W (2501e3 + 1860 t) (J/kg dry air)",
        air.enthalpy(t, w)?,
    );
    row(
        "v = 287.042 T (1 + 1.607858 W) / p (m3/kg dry air)",
        air.specific_volume(t, w)?,
    );
    row("rho = (1 + W) / v (kg/m3)", air.density(t, w)?);
    let gas = GasProperties {
        density: air.density(t, w)?,
        viscosity: props::moist_air_viscosity(t, w)?,
        conductivity: props::moist_air_conductivity(t, w)?,
        heat_capacity: props::moist_air_cp(t, w)?,
        diffusivity: props::vapour_diffusivity(t, p)?,
    };
    row("mu, Wilke (Pa s)", gas.viscosity);
    row("k, Mason-Saxena (W/(m K))", gas.conductivity);
    row("c_p (J/(kg K))", gas.heat_capacity);
    row("D_va, Marrero-Mason (m2/s)", gas.diffusivity);
    row(
        "Pr = c_p mu / k",
        gas.heat_capacity * gas.viscosity / gas.conductivity,
    );
    row(
        "Sc = mu / (rho D)",
        gas.viscosity / (gas.density * gas.diffusivity),
    );
    row(
        "h_fg at the wet bulb (J/kg)",
        props::latent_heat(air.wet_bulb(t, w)?)?,
    );
    println!();
    println!(
        "| d = 3 mm, slip (m/s), correlation | Re | Nu | Sh | alpha (W/(m2 K)) | beta (m/s) | beta_m (kg/(m2 s)) | alpha/(beta_m c_h) | film T (deg C) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (slip, corr, eps) in [
        (4.0, NusseltCorrelation::RanzMarshall, 1.0),
        (11.0, NusseltCorrelation::RanzMarshall, 1.0),
        (4.0, NusseltCorrelation::Gunn, 0.6),
        (4.0, NusseltCorrelation::WakaoKaguei, 0.45),
    ] {
        let c = TransferCoefficients::new(corr, &gas, 3e-3, slip, eps)?;
        let lewis = c.alpha / (c.beta_mass * air.humid_heat(w));
        println!(
            "| {slip}, {corr:?} (eps {eps}) | {:.1} | {:.2} | {:.2} | {:.1} | {:.4e} | {:.4e} | {:.4} | {:.3} |",
            c.reynolds,
            c.nusselt,
            c.sherwood,
            c.alpha,
            c.beta,
            c.beta_mass,
            lewis,
            air.psychrometric_wet_bulb(t, w, lewis)? - 273.15
        );
    }
    println!();
    let params = FilmParams::paper();
    let d = 3e-3;
    let m = 1500.0 * std::f64::consts::PI / 6.0 * d * d * d;
    let part = WetParticle::dry(d, m, t)?;
    let full = part.full_cover_mass(&params);
    let c = TransferCoefficients::new(NusseltCorrelation::RanzMarshall, &gas, d, 4.0, 1.0)?;
    let lewis = c.alpha / (c.beta_mass * air.humid_heat(w));
    let tf = air.psychrometric_wet_bulb(t, w, lewis)?;
    let flux = c.beta_mass * (air.saturation_humidity_ratio(tf)? - w);
    println!("| film (L = 0.1 mm) and spray | value |");
    println!("|---|---|");
    row("particle dry mass (kg)", m);
    row("A_p = pi d^2 (m2)", part.surface_area());
    row("full-cover film mass rho_l A_p L (kg)", full);
    row("full-cover moisture (kg water / kg solids)", full / m);
    row(
        "evaporation flux at the film temperature, 4 m/s (kg/(m2 s))",
        flux,
    );
    row(
        "e-folding time of the wetted area rho_l L / flux (s)",
        params.liquid_density * params.film_thickness / flux,
    );
    row("spray 5e-5 kg/s in full films per second", 5e-5 / full);
    row(
        "evaporation of 10,000 fully wetted particles (kg/s)",
        1e4 * flux * part.surface_area(),
    );
    row(
        "wetted fraction of the bed's surface that evaporates 5e-5 kg/s",
        5e-5 / (1e4 * flux * part.surface_area()),
    );
    Ok(())
}
