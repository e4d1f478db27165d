//! Small HTML builders of the page: escaped text, tables, figures, numbers.

use std::fmt::Write as _;

/// `s` with `&`, `<` and `>` escaped.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// `x` with `digits` decimals, or in exponent form when very small or large.
pub fn num(x: f64, digits: usize) -> String {
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e5) {
        format!("{x:.digits$e}")
    } else {
        format!("{x:.digits$}")
    }
}

/// An optional number, or a dash.
pub fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "–".into(), |x| num(x, digits))
}

/// An HTML table with the given header and rows (cells already HTML).
pub fn table(id: &str, caption: &str, header: &[&str], rows: &[Vec<String>]) -> String {
    let mut s = format!(
        "<div class=\"wide\"><table id=\"{id}\"><caption>{}</caption><tr>",
        esc(caption)
    );
    for h in header {
        let _ = write!(s, "<th>{}</th>", esc(h));
    }
    s.push_str("</tr>");
    for r in rows {
        s.push_str("<tr>");
        for c in r {
            let _ = write!(s, "<td>{c}</td>");
        }
        s.push_str("</tr>");
    }
    s.push_str("</table></div>");
    s
}

/// A figure: inline SVG, caption, the physics that ran and the command that regenerates it.
pub fn figure(id: &str, caption: &str, svg: Option<&str>, physics: &str, command: &str) -> String {
    let body = match svg {
        Some(s) => match s.find("<svg") {
            Some(k) => s[k..].to_string(),
            None => s.to_string(),
        },
        None => format!(
            "<p class=\"missing\">{} was not produced.</p>",
            esc(caption)
        ),
    };
    format!(
        "<figure id=\"{id}\">{body}<figcaption>{}<br><span class=\"physics\">Physics: {}.</span><br><code>{}</code></figcaption></figure>",
        esc(caption),
        esc(physics),
        esc(command)
    )
}

/// A notice where a stage's output is missing.
pub fn missing(id: &str, what: &str) -> String {
    format!(
        "<p class=\"missing\" id=\"{id}\">{} not produced</p>",
        esc(what)
    )
}
