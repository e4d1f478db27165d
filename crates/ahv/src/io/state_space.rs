//! The linear model as a MATLAB script (`ss` with state, input and output names) or a
//! python-control snippet, with the trim it was taken at in the header, so that the
//! numbers carry their context as JSBSim's `FGLinearization` output does. The JSON form is
//! the serialisation of `study::linear::LinearResult`, which also gives the [`Named`] view
//! these writers take.

/// A state space with names and the condition it was taken at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Named<'a> {
    /// A, row by row.
    pub a: &'a [Vec<f64>],
    /// B.
    pub b: &'a [Vec<f64>],
    /// C.
    pub c: &'a [Vec<f64>],
    /// D.
    pub d: &'a [Vec<f64>],
    /// State names with units.
    pub states: &'a [String],
    /// Input names with units.
    pub inputs: &'a [&'static str],
    /// Output names with units.
    pub outputs: &'a [&'static str],
    /// One line saying where it was taken (flight condition, trim).
    pub condition: &'a str,
}

fn header(comment: &str, l: &Named<'_>) -> String {
    format!("{comment} ahv linearize: {}\n", l.condition)
}

fn matrix(m: &[Vec<f64>], row: (&str, &str), sep: &str, open: &str, close: &str) -> String {
    let body: Vec<String> = m
        .iter()
        .map(|r| {
            let v: Vec<String> = r.iter().map(|v| format!("{v:e}")).collect();
            format!(
                "{}{}{}",
                row.0,
                v.join(row.1),
                if row.0.is_empty() { "" } else { "]" }
            )
        })
        .collect();
    format!("{open}{}{close}", body.join(sep))
}

fn quoted(names: &[impl AsRef<str>], open: &str, close: &str) -> String {
    let q: Vec<String> = names.iter().map(|s| format!("'{}'", s.as_ref())).collect();
    format!("{open}{}{close}", q.join(", "))
}

/// A MATLAB script building the named `ss(A, B, C, D)`.
pub fn matlab(l: &Named<'_>) -> String {
    let m = |x: &[Vec<f64>]| matrix(x, ("", " "), "; ", "[", "]");
    format!(
        "{}A = {};\nB = {};\nC = {};\nD = {};\n\
         sys = ss(A, B, C, D, 'StateName', {}, 'InputName', {}, 'OutputName', {});\n",
        header("%", l),
        m(l.a),
        m(l.b),
        m(l.c),
        m(l.d),
        quoted(l.states, "{", "}"),
        quoted(l.inputs, "{", "}"),
        quoted(l.outputs, "{", "}"),
    )
}

/// A Python snippet building the named `control.ss(A, B, C, D)`.
pub fn python(l: &Named<'_>) -> String {
    let m = |x: &[Vec<f64>]| matrix(x, ("[", ", "), ",\n    ", "np.array([", "])");
    format!(
        "{}import numpy as np\nimport control\n\n\
         A = {}\nB = {}\nC = {}\nD = {}\n\
         sys = control.ss(A, B, C, D, states={}, inputs={}, outputs={})\n",
        header("#", l),
        m(l.a),
        m(l.b),
        m(l.c),
        m(l.d),
        quoted(l.states, "[", "]"),
        quoted(l.inputs, "[", "]"),
        quoted(l.outputs, "[", "]"),
    )
}
