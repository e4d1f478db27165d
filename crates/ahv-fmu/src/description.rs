//! `modelDescription.xml` (FMI 2.0.4 §2.2) from the variable table and the export: the
//! co-simulation capabilities, the units, every variable with its causality, start value and
//! limits, and the model structure (outputs and initial unknowns with their dependencies).

use std::fmt::Write as _;

use crate::export::Export;
use crate::variables::{Causality, Quantity, Variable, table};

/// The trim at the export's start parameters: the inputs' start values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartTrim {
    /// δe (rad).
    pub elevator: f64,
    /// δT.
    pub fer: f64,
}

/// What the description needs of the vehicle beyond the export.
#[derive(Debug, Clone, PartialEq)]
pub struct Facts {
    /// One line naming the vehicle (its file, or the embedded default).
    pub vehicle: String,
    /// The trim at the export's start parameters.
    pub trim: StartTrim,
    /// `(δe min, δe max)` rad and `(δT min, δT max)`.
    pub limits: [(f64, f64); 2],
    /// The tool and version that wrote it.
    pub generation_tool: String,
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Shortest text that reads back as the same f64.
fn real(v: f64) -> String {
    let s = format!("{v:?}");
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}

/// The XML text.
pub fn model_description(export: &Export, facts: &Facts) -> String {
    let vars = table(export.modes);
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="ahv" guid="{}" description="{}" generationTool="{}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        escape(&export.guid),
        escape(&format!(
            "Flexible air-breathing hypersonic vehicle, longitudinal: {} ({} bending mode{}, {})",
            facts.vehicle,
            export.modes,
            if export.modes == 1 { "" } else { "s" },
            if export.viscous {
                "viscous"
            } else {
                "inviscid"
            },
        )),
        escape(&facts.generation_tool),
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="ahv" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );
    x += r#"  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="K"><BaseUnit K="1"/></Unit>
    <Unit name="Pa"><BaseUnit kg="1" m="-1" s="-2"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="g"><BaseUnit m="1" s="-2" factor="9.80665"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="an output given from an earlier time: the model has no value at the current state and inputs"/>
    <Category name="logStatusError" description="a refused call, with the quantity, value and limit"/>
    <Category name="logStatusDiscard" description="a step stopped early: unstart, choke or leaving the envelope"/>
    <Category name="logStatusFatal" description="an internal error: the instance cannot be used"/>
    <Category name="logEvents" description="initialisation: the trim found"/>
  </LogCategories>
"#;
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0" stopTime="10" stepSize="{}"/>"#,
        real(export.step_s)
    );
    x += "  <ModelVariables>\n";
    for (vr, v) in vars.iter().enumerate() {
        let (causality, variability, initial) = match v.causality {
            Causality::Parameter => ("parameter", "fixed", Some("exact")),
            Causality::CalculatedParameter => ("calculatedParameter", "fixed", Some("calculated")),
            Causality::Input => ("input", "continuous", None),
            Causality::Output => ("output", "continuous", Some("calculated")),
        };
        let _ = write!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{vr}" description="{}" causality="{causality}" variability="{variability}""#,
            escape(&v.name),
            escape(&v.description),
        );
        if let Some(i) = initial {
            let _ = write!(x, r#" initial="{i}""#);
        }
        x += "><Real";
        if let Some(u) = v.unit {
            let _ = write!(x, r#" unit="{u}""#);
            if u.starts_with("rad") {
                let _ = write!(x, r#" displayUnit="{}""#, u.replace("rad", "deg"));
            }
        }
        let (start, range) = attributes(v, export, facts);
        if let Some((lo, hi)) = range {
            let _ = write!(x, r#" min="{}" max="{}""#, real(lo), real(hi));
        }
        if let Some(s) = start {
            let _ = write!(x, r#" start="{}""#, real(s));
        }
        x += "/></ScalarVariable>\n";
    }
    x += "  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n";
    let index = |q: Quantity| {
        vars.iter()
            .position(|v| v.quantity == q)
            .map_or(0, |i| i + 1)
    };
    let inputs = format!("{} {}", index(Quantity::Elevator), index(Quantity::Fer));
    for (i, v) in vars.iter().enumerate() {
        if v.causality == Causality::Output {
            let deps = if v.quantity.feedthrough() {
                inputs.as_str()
            } else {
                ""
            };
            let _ = writeln!(
                x,
                r#"      <Unknown index="{}" dependencies="{deps}"/>"#,
                i + 1
            );
        }
    }
    x += "    </Outputs>\n    <InitialUnknowns>\n";
    for (i, v) in vars.iter().enumerate() {
        if matches!(
            v.causality,
            Causality::Output | Causality::CalculatedParameter
        ) {
            // Every initial unknown depends on the trim's parameters; the feedthrough
            // outputs and the states (through the trim's held controls) on the inputs too.
            let _ = writeln!(x, r#"      <Unknown index="{}"/>"#, i + 1);
        }
    }
    x += "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n";
    x
}

/// A variable's start value and range.
fn attributes(v: &Variable, e: &Export, f: &Facts) -> (Option<f64>, Option<(f64, f64)>) {
    match v.quantity {
        Quantity::TrimMach => (Some(e.mach), None),
        Quantity::TrimAltitude => (Some(e.altitude_m), Some((0.0, 86_000.0))),
        Quantity::StructureTemperature => (Some(e.structure_temperature), None),
        Quantity::Step => (Some(e.step_s), Some((1e-9, 1.0))),
        Quantity::Elevator => (Some(f.trim.elevator), Some(f.limits[0])),
        Quantity::Fer => (Some(f.trim.fer), Some(f.limits[1])),
        _ => (None, None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every variable once, in value-reference order; every output in `<Outputs>` and, with
    /// the calculated parameters, in `<InitialUnknowns>`; feedthrough outputs depend on both
    /// inputs, the states on none.
    #[test]
    fn structure_is_complete() {
        let d = ahv::description::Description::default_vehicle();
        let e = Export::new(&d, 2, true, 8.0, 25_000.0, 310.15, 0.01);
        let f = Facts {
            vehicle: "v & <w>".to_string(),
            trim: StartTrim {
                elevator: 0.05,
                fer: 0.2,
            },
            limits: [(-0.3, 0.3), (0.0, 1.0)],
            generation_tool: "ahv test".to_string(),
        };
        let x = model_description(&e, &f);
        let vars = table(2);
        assert_eq!(x.matches("<ScalarVariable ").count(), vars.len());
        for (vr, v) in vars.iter().enumerate() {
            assert!(x.contains(&format!(r#"name="{}" valueReference="{vr}""#, v.name)));
        }
        let outputs = vars
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count();
        let section = |tag: &str| {
            let open = format!("<{tag}>");
            let close = format!("</{tag}>");
            x.split(&open)
                .nth(1)
                .and_then(|s| s.split(&close).next())
                .unwrap_or("")
                .to_string()
        };
        assert_eq!(section("Outputs").matches("<Unknown").count(), outputs);
        assert_eq!(
            section("InitialUnknowns").matches("<Unknown").count(),
            outputs + 3
        );
        assert!(section("Outputs").contains(r#"dependencies="5 6""#));
        assert!(x.contains("v &amp; &lt;w&gt;"));
        assert!(x.contains(r#"min="-0.3" max="0.3" start="0.05""#));
    }
}
