//! Figures and the report of ahv: the house style and one function per figure, each
//! returning a self-contained SVG document as text.

pub mod chart;
pub mod figures;
pub mod report;
pub mod three_view;
