//! A small coefficient database around the Mach 8 cruise trim, polynomial fits of it
//! (paper §4, eq. 39) judged on held-out points, and the fitted model trimmed like the full
//! physics — the library alone.
//!
//! `cargo run --release -p ahv --example database_and_fit`

use ahv::description::Description;
use ahv::fit::FitSettings;
use ahv::study::Physics;
use ahv::study::database::{Database, DatabaseRequest, FitRequest, GridChoice};
use ahv::study::trim::TrimRequest;
use ahv::vehicle::Options;

fn main() -> Result<(), ahv::Error> {
    let d = Description::default_vehicle();
    let options = Options::default().with_viscous(false);
    let db = DatabaseRequest {
        grid: GridChoice::AroundTrim {
            mach: 8.0,
            levels: 3,
        },
        altitude: 25_000.0,
        holdout: 50,
        seed: 1,
        options,
    }
    .run(&d, &())?;
    println!("{} rows, {} held out", db.rows.len(), db.holdout.len());
    let fit = FitRequest {
        settings: FitSettings::default(),
        database: "in memory".into(),
        altitude: db.altitude,
        structure_temperature: options.structure_temperature,
        vehicle_sha256: Some(db.vehicle_sha256.clone()),
    }
    .run(
        &d,
        &Database::samples(&db.rows),
        &Database::samples(&db.holdout),
    )?;
    for q in &fit.quality {
        println!(
            "{}: {} terms, RE {:.3} % on the grid, {} % held out (paper {} %)",
            q.coefficient,
            q.terms,
            q.re_fit_percent,
            q.re_holdout_percent
                .map_or("–".into(), |r| format!("{r:.3}")),
            q.paper_re_percent
        );
    }
    let mut physics = Physics::fitted("in memory", fit.model);
    physics.options = options;
    let fitted = TrimRequest {
        mach: 8.0,
        altitude: 25_000.0,
        physics,
    }
    .run(&d)?;
    let full = TrimRequest {
        mach: 8.0,
        altitude: 25_000.0,
        physics: Physics::full(options),
    }
    .run(&d)?;
    println!(
        "trim α: fitted {:.4}°, full {:.4}°",
        fitted.trim.alpha.to_degrees(),
        full.trim.alpha.to_degrees()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    /// The tests run the example: it stays runnable.
    #[test]
    fn runs() {
        super::main().expect("the example runs");
    }
}
