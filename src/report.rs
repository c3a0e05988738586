//! Markdown tables from `granflow verify --json` output, for the book: the
//! verification chapters are built from the JSON lines, never typed by hand.

use std::collections::BTreeMap;
use std::fmt::Write;

use serde_json::Value;

/// An error reading verification JSON lines.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A line that is not a JSON object of the verify interface.
    #[error("line {line}: {message}")]
    BadLine {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
}

fn num(v: &Value) -> String {
    match v {
        Value::Number(n) => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            if n.is_u64() || n.is_i64() {
                format!("{x}")
            } else if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e5) {
                format!("{x:.4e}")
            } else {
                format!("{x:.6}")
            }
        }
        Value::String(s) => s.clone(),
        Value::Bool(b) => b.to_string(),
        Value::Null => String::new(),
        other => other.to_string(),
    }
}

fn parse(text: &str) -> Result<Vec<Value>, ReportError> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            let v: Value = serde_json::from_str(l).map_err(|e| ReportError::BadLine {
                line: i + 1,
                message: e.to_string(),
            })?;
            for key in [
                "case",
                "quantity",
                "reference",
                "value",
                "tolerance",
                "pass",
            ] {
                if v.get(key).is_none() {
                    return Err(ReportError::BadLine {
                        line: i + 1,
                        message: format!("missing key {key:?}"),
                    });
                }
            }
            Ok(v)
        })
        .collect()
}

fn error_of(v: &Value) -> String {
    v.get("rel_error")
        .map(|e| format!("{} (rel)", num(e)))
        .or_else(|| v.get("abs_error").map(|e| format!("{} (abs)", num(e))))
        .unwrap_or_default()
}

/// One table per case: quantity, reference, value, error, tolerance, pass,
/// cost and parameters.
pub fn tables(text: &str) -> Result<String, ReportError> {
    let rows = parse(text)?;
    let mut by_case: BTreeMap<String, Vec<&Value>> = BTreeMap::new();
    for r in &rows {
        by_case.entry(num(&r["case"])).or_default().push(r);
    }
    let mut out = String::new();
    for (case, rs) in by_case {
        let passed = rs.iter().filter(|r| r["pass"] == Value::Bool(true)).count();
        let _ = writeln!(
            out,
            "\n#### `{case}`: {passed} of {} quantities pass\n",
            rs.len()
        );
        out.push_str(
            "| quantity | reference | value | error | tolerance | pass | wall s | parameters |\n",
        );
        out.push_str("|---|---|---|---|---|---|---|---|\n");
        for r in rs {
            let params = r
                .get("params")
                .and_then(Value::as_object)
                .map(|m| {
                    m.iter()
                        .map(|(k, v)| format!("{k}={}", num(v)))
                        .collect::<Vec<_>>()
                        .join(", ")
                })
                .unwrap_or_default();
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                num(&r["quantity"]),
                num(&r["reference"]),
                num(&r["value"]),
                error_of(r),
                num(&r["tolerance"]),
                if r["pass"] == Value::Bool(true) {
                    "yes"
                } else {
                    "**no**"
                },
                r.get("wall_s").map(num).unwrap_or_default(),
                params
            );
        }
    }
    Ok(out)
}

/// A sweep as error against cost: one row per value of the knob `knob`
/// (a parameter name), one column per quantity (its error), and the largest
/// `cost_per_impact_s` and `steps_per_contact` of the row.
pub fn sweep_table(text: &str, knob: &str) -> Result<String, ReportError> {
    let rows = parse(text)?;
    let mut quantities: Vec<String> = Vec::new();
    let mut table: BTreeMap<String, (f64, BTreeMap<String, String>, f64, f64)> = BTreeMap::new();
    for r in &rows {
        let params = r.get("params").and_then(Value::as_object);
        let k = params
            .and_then(|p| p.get(knob))
            .and_then(Value::as_f64)
            .unwrap_or(f64::NAN);
        let q = num(&r["quantity"]);
        if !quantities.contains(&q) {
            quantities.push(q.clone());
        }
        let cost = params
            .and_then(|p| p.get("cost_per_impact_s"))
            .and_then(Value::as_f64)
            .unwrap_or(0.0);
        let steps = params
            .and_then(|p| p.get("steps_per_contact"))
            .and_then(Value::as_f64)
            .unwrap_or(0.0);
        // Sort rows by the knob, descending (coarse first).
        let key = format!("{:020.12}", 1e6 - k);
        let e = table.entry(key).or_insert((k, BTreeMap::new(), 0.0, 0.0));
        let err = r
            .get("rel_error")
            .or_else(|| r.get("abs_error"))
            .map(num)
            .unwrap_or_default();
        e.1.insert(q, err);
        e.2 = e.2.max(cost);
        e.3 = e.3.max(steps);
    }
    let with_cost = table.values().any(|r| r.2 > 0.0 || r.3 > 0.0);
    let mut out = String::new();
    let _ = write!(out, "| {knob} |");
    if with_cost {
        out.push_str(" steps per contact | cost per impact (s) |");
    }
    for q in &quantities {
        let _ = write!(out, " {q} |");
    }
    out.push('\n');
    out.push_str("|---|");
    if with_cost {
        out.push_str("---|---|");
    }
    for _ in &quantities {
        out.push_str("---|");
    }
    out.push('\n');
    for (_, (k, errs, cost, steps)) in table {
        let kv = serde_json::Number::from_f64(k)
            .map(Value::Number)
            .unwrap_or(Value::Null);
        let _ = write!(out, "| {} |", num(&kv));
        if with_cost {
            let _ = write!(out, " {steps} | {cost:.3e} |");
        }
        for q in &quantities {
            let _ = write!(out, " {} |", errs.get(q).map(String::as_str).unwrap_or(""));
        }
        out.push('\n');
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const LINE: &str = r#"{"case":"c","quantity":"q","reference":1.0,"value":1.001,"rel_error":0.001,"tolerance":0.005,"pass":true,"wall_s":0.1,"params":{"dt":2e-6,"dt_over_rayleigh":0.5}}"#;

    #[test]
    fn renders_a_table() {
        let t = tables(LINE).unwrap();
        assert!(t.contains("| q | 1.000000 | 1.001000 | 0.001000 (rel) | 0.005000 | yes |"));
        let s = sweep_table(LINE, "dt_over_rayleigh").unwrap();
        assert!(s.contains("| 0.500000 |"), "{s}");
    }

    #[test]
    fn rejects_bad_lines() {
        let e = tables("{\"case\":1}").unwrap_err();
        assert!(e.to_string().contains("missing key"));
        assert!(tables("not json").is_err());
    }
}
