//! `--model` flags shared by the flight commands: the full coupled physics or a fitted
//! model (`--model fit.json|paper`), turned into the library's [`Physics`].

use ahv::description::Description;
use ahv::study::Physics;
use ahv::vehicle::Options;
use clap::Args;

use crate::commands::fit::{PaperChoice, load_model};

/// `--model` flags shared by the flight commands.
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// Run on a fitted model instead of the full physics: an `ahv fit` output, or "paper"
    /// for the paper's published polynomials
    #[arg(long, value_name = "FILE.json|paper")]
    pub model: Option<String>,
    /// Input normalisation of `--model paper` (the paper does not state it; docs/fit.md)
    #[arg(long, value_enum, default_value = "a")]
    pub paper_normalisation: PaperChoice,
}

impl ModelArgs {
    /// The physics these flags choose for vehicle `d`, assembled with `options`.
    pub fn physics(&self, d: &Description, options: Options) -> anyhow::Result<Physics> {
        if self.model.is_some() && options.modes != 1 {
            return Err(anyhow::anyhow!(
                "a fitted model has exactly one bending mode (--modes {} given)",
                options.modes
            ));
        }
        let mut p = match &self.model {
            None => Physics::full(options),
            Some(spec) => Physics::fitted(spec, load_model(spec, self.paper_normalisation, d)?),
        };
        p.options = options;
        Ok(p)
    }
}
