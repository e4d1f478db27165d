//! Trim the default vehicle in level cruise at Mach 8, 25 km with the full physics,
//! linearize it and hand the state space to MATLAB and python-control — the library alone,
//! no command line.
//!
//! `cargo run --release -p ahv --example trim_and_linearize`

use ahv::description::Description;
use ahv::io::state_space;
use ahv::study::Physics;
use ahv::study::linear::LinearRequest;
use ahv::study::open_loop::OpenLoopRequest;

fn main() -> Result<(), ahv::Error> {
    let d = Description::default_vehicle();
    let l = LinearRequest {
        mach: 8.0,
        altitude: 25_000.0,
        physics: Physics::default(),
    }
    .run(&d)?;
    let t = &l.trim;
    println!(
        "trim: α = {:.4}°, δe = {:.4}°, δT = {:.4}, η = {:.4}",
        t.alpha.to_degrees(),
        t.elevator.to_degrees(),
        t.fer,
        t.eta[0]
    );
    for p in &l.poles {
        println!("pole {:>12.5} {:+12.5}i  {}", p.re, p.im, p.kind);
    }
    for z in &l.zeros.elevator_to_gamma {
        println!("zero δe→γ {:>10.5} {:+10.5}i", z.re, z.im);
    }
    // The same linear model as a MATLAB script and a python-control snippet.
    let condition = l.condition();
    let m = state_space::matlab(&l.named(&condition));
    let py = state_space::python(&l.named(&condition));
    println!(
        "MATLAB script: {} lines; Python: {} lines",
        m.lines().count(),
        py.lines().count()
    );

    // What limits a controller closed on it.
    let o = OpenLoopRequest::default().run(&d)?;
    if let Some(b) = o.limits.peak_sensitivity_bound {
        println!("any loop closed on δe → γ has a peak sensitivity ≥ {b:.3}");
    }
    for u in &o.limits.unstable {
        println!(
            "unstable {} pole doubles in {:.3} s",
            u.kind, u.time_to_double_s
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
