//! Every verification case as its own test (quick settings): one failure
//! does not hide the others, and `cargo test --test each_case -- CASE`
//! runs one. Each quantity must pass its tolerance.

use granflow::verify::{self, Options};
use libtest_mimic::{Arguments, Failed, Trial};

fn main() {
    let args = Arguments::from_args();
    let trials = verify::cases()
        .into_iter()
        .map(|case| {
            Trial::test(case.name, move || {
                let qs = (case.run)(&Options { quick: true });
                if qs.is_empty() {
                    return Err(Failed::from(format!("{} produced no quantity", case.name)));
                }
                let failed: Vec<String> = qs
                    .iter()
                    .filter(|q| !q.pass)
                    .map(|q| {
                        format!(
                            "{}: value {} reference {} error {} > {}",
                            q.quantity,
                            q.value,
                            q.reference,
                            q.error(),
                            q.tolerance
                        )
                    })
                    .collect();
                if failed.is_empty() {
                    Ok(())
                } else {
                    Err(Failed::from(failed.join("\n")))
                }
            })
        })
        .collect();
    libtest_mimic::run(&args, trials).exit();
}
