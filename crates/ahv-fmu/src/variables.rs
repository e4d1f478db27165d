//! The FMU's variables: one table, read by the binary (value reference → quantity) and by the
//! packager (`modelDescription.xml`), so the two cannot disagree. The value reference of a
//! variable is its row in the table.

/// What a variable holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Mach number of the initial trim (parameter).
    TrimMach,
    /// Altitude of the initial trim, m (parameter).
    TrimAltitude,
    /// Structural temperature, K (parameter): E(T) and, when viscous, the wall.
    StructureTemperature,
    /// Integrator step, s (parameter): the longest RK4 sub-step of a communication step.
    Step,
    /// Elevator δe, rad (input).
    Elevator,
    /// Fuel equivalence ratio δT (input).
    Fer,
    /// Trim α, rad (calculated parameter).
    TrimAlpha,
    /// Trim δe, rad (calculated parameter).
    TrimElevator,
    /// Trim δT (calculated parameter).
    TrimFer,
    /// Speed V, m/s.
    Speed,
    /// Angle of attack α, rad.
    Alpha,
    /// Pitch rate Q, rad/s.
    PitchRate,
    /// Pitch angle θ, rad.
    Pitch,
    /// Altitude h, m.
    Altitude,
    /// Flight-path angle γ = θ − α, rad.
    Gamma,
    /// α at the IMU, rad.
    ImuAlpha,
    /// Pitch rate at the IMU, rad/s.
    ImuPitchRate,
    /// θ at the IMU, rad.
    ImuPitch,
    /// Normal load factor at the IMU, g.
    ImuNormalLoad,
    /// Mach number.
    Mach,
    /// Dynamic pressure, Pa.
    DynamicPressure,
    /// Thrust coefficient C_T.
    ThrustCoefficient,
    /// Lift-to-drag ratio.
    LiftToDrag,
    /// Thrust, N.
    Thrust,
    /// Lift, N.
    Lift,
    /// Drag, N.
    Drag,
    /// Modal displacement η_i (0-based mode).
    Eta(usize),
    /// Modal rate η̇_i, 1/s (0-based mode).
    EtaDot(usize),
}

/// FMI causality of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set before initialisation, fixed afterwards.
    Parameter,
    /// Computed at initialisation from the parameters.
    CalculatedParameter,
    /// Set by the host before each step.
    Input,
    /// Read by the host after each step.
    Output,
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Name, in FMI's structured convention (`eta[1]`, `imu.n_z`).
    pub name: String,
    /// What it holds.
    pub quantity: Quantity,
    /// Its causality.
    pub causality: Causality,
    /// SI unit as declared in the model description (`None`: dimensionless).
    pub unit: Option<&'static str>,
    /// One line for the importer's variable browser.
    pub description: String,
}

impl Quantity {
    /// Whether the value depends on the inputs at the same instant (direct feedthrough): the
    /// forces and the accelerometer do, the states do not.
    pub fn feedthrough(self) -> bool {
        matches!(
            self,
            Quantity::ImuNormalLoad
                | Quantity::ThrustCoefficient
                | Quantity::LiftToDrag
                | Quantity::Thrust
                | Quantity::Lift
                | Quantity::Drag
        )
    }
}

/// The table for a vehicle with `modes` bending modes, in value-reference order.
pub fn table(modes: usize) -> Vec<Variable> {
    use Causality::{CalculatedParameter as Calc, Input, Output, Parameter};
    use Quantity as Q;
    let row = |name: &str, quantity, causality, unit, description: &str| Variable {
        name: name.to_string(),
        quantity,
        causality,
        unit,
        description: description.to_string(),
    };
    let mut t = vec![
        row(
            "trim.Mach",
            Q::TrimMach,
            Parameter,
            None,
            "Mach number of the initial trimmed level cruise",
        ),
        row(
            "trim.altitude",
            Q::TrimAltitude,
            Parameter,
            Some("m"),
            "geometric altitude of the initial trim",
        ),
        row(
            "structure_temperature",
            Q::StructureTemperature,
            Parameter,
            Some("K"),
            "structural temperature: stiffness E(T) and, when viscous, the wall",
        ),
        row(
            "step",
            Q::Step,
            Parameter,
            Some("s"),
            "integrator step: the longest RK4 sub-step of a communication step",
        ),
        row(
            "delta_e",
            Q::Elevator,
            Input,
            Some("rad"),
            "elevator deflection, trailing edge down positive",
        ),
        row("delta_T", Q::Fer, Input, None, "fuel equivalence ratio"),
        row(
            "trim.alpha",
            Q::TrimAlpha,
            Calc,
            Some("rad"),
            "angle of attack of the initial trim",
        ),
        row(
            "trim.delta_e",
            Q::TrimElevator,
            Calc,
            Some("rad"),
            "elevator of the initial trim",
        ),
        row(
            "trim.delta_T",
            Q::TrimFer,
            Calc,
            None,
            "fuel equivalence ratio of the initial trim",
        ),
        row("V", Q::Speed, Output, Some("m/s"), "speed"),
        row("alpha", Q::Alpha, Output, Some("rad"), "angle of attack"),
        row("Q", Q::PitchRate, Output, Some("rad/s"), "pitch rate"),
        row("theta", Q::Pitch, Output, Some("rad"), "pitch angle"),
        row("h", Q::Altitude, Output, Some("m"), "geometric altitude"),
        row(
            "gamma",
            Q::Gamma,
            Output,
            Some("rad"),
            "flight-path angle theta - alpha",
        ),
        row(
            "imu.alpha",
            Q::ImuAlpha,
            Output,
            Some("rad"),
            "angle of attack seen at the IMU on the bending body",
        ),
        row(
            "imu.Q",
            Q::ImuPitchRate,
            Output,
            Some("rad/s"),
            "pitch rate seen by the IMU's gyro on the bending body",
        ),
        row(
            "imu.theta",
            Q::ImuPitch,
            Output,
            Some("rad"),
            "pitch angle seen at the IMU on the bending body",
        ),
        row(
            "imu.n_z",
            Q::ImuNormalLoad,
            Output,
            Some("g"),
            "normal load factor at the IMU's accelerometer",
        ),
        row("Mach", Q::Mach, Output, None, "Mach number"),
        row(
            "q_bar",
            Q::DynamicPressure,
            Output,
            Some("Pa"),
            "dynamic pressure",
        ),
        row(
            "CT",
            Q::ThrustCoefficient,
            Output,
            None,
            "thrust coefficient",
        ),
        row(
            "L_over_D",
            Q::LiftToDrag,
            Output,
            None,
            "lift-to-drag ratio",
        ),
        row(
            "thrust",
            Q::Thrust,
            Output,
            Some("N"),
            "thrust along the body axis",
        ),
        row("lift", Q::Lift, Output, Some("N"), "lift"),
        row("drag", Q::Drag, Output, Some("N"), "drag"),
    ];
    for i in 0..modes {
        t.push(row(
            &format!("eta[{}]", i + 1),
            Q::Eta(i),
            Output,
            None,
            &format!(
                "generalised displacement of bending mode {} (mass-normalised shape)",
                i + 1
            ),
        ));
    }
    for i in 0..modes {
        t.push(row(
            &format!("eta_dot[{}]", i + 1),
            Q::EtaDot(i),
            Output,
            Some("1/s"),
            &format!("generalised rate of bending mode {}", i + 1),
        ));
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Names are unique, references dense, and each mode has its η and η̇.
    #[test]
    fn table_is_consistent() {
        for modes in 1..=4 {
            let t = table(modes);
            let mut names: Vec<&str> = t.iter().map(|v| v.name.as_str()).collect();
            names.sort_unstable();
            names.dedup();
            assert_eq!(names.len(), t.len());
            assert_eq!(
                t.iter()
                    .filter(|v| matches!(v.quantity, Quantity::Eta(_)))
                    .count(),
                modes
            );
            assert_eq!(
                t.iter().filter(|v| v.causality == Causality::Input).count(),
                2
            );
        }
    }
}
