//! The scramjet-powered envelope of the default vehicle on a coarse Mach × altitude map
//! (the paper's Fig. 10), inviscid for speed, cells in parallel, rows in a fixed order.
//!
//! `cargo run --release -p ahv --example trim_map`

use ahv::description::Description;
use ahv::study::Physics;
use ahv::study::trim::TrimMapRequest;
use ahv::vehicle::Options;

fn main() -> Result<(), ahv::Error> {
    let d = Description::default_vehicle();
    let map = TrimMapRequest {
        machs: vec![6.0, 7.0, 8.0, 9.0],
        altitudes: vec![24_000.0, 26_000.0, 28_000.0],
        physics: Physics::full(Options::default().with_viscous(false)),
    }
    .run(&d)?;
    println!("{} of {} cells trim", map.trimmed(), map.cells.len());
    for e in map.envelope() {
        println!(
            "Mach {:>4}: trims from {:.0} to {:.0} m",
            e.mach, e.lower, e.upper
        );
    }
    for c in map.cells.iter().filter(|c| !c.trimmed) {
        println!(
            "Mach {} at {} m: {}",
            c.mach,
            c.altitude,
            c.reason.as_deref().unwrap_or("")
        );
    }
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
