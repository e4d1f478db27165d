//! The analyses know no concrete vehicle: trim and linearize the Wang–Stengel winged cone
//! (JGCD 23(4), 2000) at its published cruise, V = 15 060 ft/s at 110 000 ft, with the same
//! trim and linear-analysis code as the wave-rider.
//!
//! `cargo run --release -p ahv --example winged_cone`

use ahv::linear::analyse;
use ahv::model::Model;
use ahv::trim::trim_at_speed;
use ahv::winged_cone::WingedCone;

fn main() -> Result<(), ahv::Error> {
    const FT: f64 = 0.3048;
    // The trim bounds and the atmosphere are the model's own.
    let t = trim_at_speed(
        &WingedCone,
        15_060.0 * FT,
        110_000.0 * FT,
        &WingedCone.trim_settings(),
    )?;
    println!(
        "trim: α = {:.4} rad (published 0.0315), β = {:.3} (0.183), δe = {:.4} rad (−0.0066)",
        t.alpha, t.fer, t.elevator
    );
    let a = analyse(&WingedCone, &t.state, &[t.elevator, t.fer])?;
    for m in &a.modes {
        println!(
            "pole {:>12.5} {:+10.5}i  {}",
            m.eigenvalue.re,
            m.eigenvalue.im,
            m.kind.name()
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
