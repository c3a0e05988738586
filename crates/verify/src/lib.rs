//! # granflow-verify
//!
//! Verification cases: each compares a computed quantity with a reference
//! that no one here wrote (an analytic solution, a published table, a
//! conservation law) and reports the error with the cost.
//!
//! `granflow verify --json` prints one JSON object per line and quantity
//! (the interface of DESIGN.md); `--sweep` repeats a case over its cost knob.

#![warn(missing_docs)]

mod chung_ooi;
mod coupling;
mod dem;
mod gas;
pub use dem::{DropOutcome, three_body_drop};
pub use gas::{CavityResult, run_cavity};
mod drag;
mod heat;
mod hertz;
mod pbe;
mod psychro;
mod spray;
mod walls;
mod wet;

use std::time::Instant;

use serde::Serialize;
use serde_json::{Map, Value};

/// One verified quantity.
#[derive(Debug, Clone, Serialize)]
pub struct Quantity {
    /// Case name.
    pub case: &'static str,
    /// Quantity name.
    pub quantity: String,
    /// Reference value.
    pub reference: f64,
    /// Computed value.
    pub value: f64,
    /// `|value - reference| / |reference|`, when the reference is not zero.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rel_error: Option<f64>,
    /// `|value - reference|`, when the reference is zero (conservation laws).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub abs_error: Option<f64>,
    /// Tolerance on the error given.
    pub tolerance: f64,
    /// Whether the error is within the tolerance.
    pub pass: bool,
    /// Wall time spent computing this quantity (s).
    pub wall_s: f64,
    /// Parameters of the computation (step, speed, ...).
    pub params: Map<String, Value>,
}

impl Quantity {
    /// A relative-error quantity (or absolute, when `reference == 0`).
    pub fn new(
        case: &'static str,
        quantity: impl Into<String>,
        reference: f64,
        value: f64,
        tolerance: f64,
        wall_s: f64,
    ) -> Self {
        let err = (value - reference).abs();
        if reference == 0.0 {
            Self::build(
                case,
                quantity.into(),
                reference,
                value,
                tolerance,
                wall_s,
                (None, Some(err)),
            )
        } else {
            Self::build(
                case,
                quantity.into(),
                reference,
                value,
                tolerance,
                wall_s,
                (Some(err / reference.abs()), None),
            )
        }
    }

    /// An absolute-error quantity: `|value - reference| <= tolerance` in the
    /// quantity's own unit (a temperature in K, a conservation residual).
    pub fn absolute(
        case: &'static str,
        quantity: impl Into<String>,
        reference: f64,
        value: f64,
        tolerance: f64,
        wall_s: f64,
    ) -> Self {
        let err = (value - reference).abs();
        Self::build(
            case,
            quantity.into(),
            reference,
            value,
            tolerance,
            wall_s,
            (None, Some(err)),
        )
    }

    fn build(
        case: &'static str,
        quantity: String,
        reference: f64,
        value: f64,
        tolerance: f64,
        wall_s: f64,
        (rel_error, abs_error): (Option<f64>, Option<f64>),
    ) -> Self {
        let e = rel_error.or(abs_error).unwrap_or(f64::NAN);
        Self {
            case,
            quantity,
            reference,
            value,
            rel_error,
            abs_error,
            tolerance,
            pass: e <= tolerance && value.is_finite(),
            wall_s,
            params: Map::new(),
        }
    }

    /// Add a parameter.
    pub fn param(mut self, key: &str, value: impl Into<Value>) -> Self {
        self.params.insert(key.to_string(), value.into());
        self
    }

    /// The error that was compared with the tolerance.
    pub fn error(&self) -> f64 {
        self.rel_error.or(self.abs_error).unwrap_or(f64::NAN)
    }
}

/// How a case runs.
#[derive(Debug, Clone, Copy, Default)]
pub struct Options {
    /// Fewer settings (CI-sized).
    pub quick: bool,
}

/// A verification case.
pub struct Case {
    /// Name on the command line.
    pub name: &'static str,
    /// One line of description.
    pub description: &'static str,
    /// The verification.
    pub run: fn(&Options) -> Vec<Quantity>,
    /// The sweep over the cost knob, if the case has one.
    pub sweep: Option<fn(&Options) -> Vec<Quantity>>,
}

/// Every case, in order.
pub fn cases() -> Vec<Case> {
    let mut v = vec![hertz::case(), chung_ooi::case()];
    v.extend(drag::cases());
    v.extend(psychro::cases());
    v.extend(spray::cases());
    v.extend(walls::cases());
    v.extend(dem::cases());
    v.extend(gas::cases());
    v.extend(coupling::cases());
    v.extend(heat::cases());
    v.extend(wet::cases());
    v.extend(pbe::cases());
    v
}

/// Look a case up by name.
pub fn find(name: &str) -> Option<Case> {
    cases().into_iter().find(|c| c.name == name)
}

/// Rows of a CSV file with a header line: (header, rows of numbers; an
/// empty field is NaN).
pub fn csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let header = lines
        .next()
        .map(|h| h.split(',').map(|s| s.trim().to_string()).collect())
        .unwrap_or_default();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|s| s.trim().parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

/// Time a closure: its result and the seconds it took.
pub fn timed<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let t = Instant::now();
    let r = f();
    (r, t.elapsed().as_secs_f64())
}
