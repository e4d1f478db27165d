//! Arbitrary command lines: every run exits 0 or 2 (an error is one line on stderr, not a
//! panic), within the campaign's time and memory limits.
//!
//! The bytes pick a command and then flags of that command from its own clap definition
//! (`ahv_cli::command`), each with a value drawn from hostile tokens or taken raw from the
//! input. Commands whose legitimate work runs to minutes (the report, sweeps of trims,
//! flights, Monte Carlo) are left out: a fuzzer's timeout there would say nothing. Run it
//! from a scratch folder, since outputs are written where their flags say; each run first
//! writes the default vehicle there as `vehicle.toml`, one of the tokens.
#![no_main]

use libfuzzer_sys::fuzz_target;

/// Cheap commands: each finishes in well under a second at its defaults.
const COMMANDS: &[&[&str]] = &[
    &["atmosphere"],
    &["aero"],
    &["structure"],
    &["engine"],
    &["trim"],
    &["linearize"],
    &["sensitivity"],
    &["validate"],
    &["vehicle", "check"],
    &["vehicle", "default"],
    &["geometry", "summary"],
    &["geometry", "export"],
    &["control", "design"],
];

/// Values a hostile user types: limits, non-numbers, inverted ranges, special files.
const TOKENS: &[&str] = &[
    "0",
    "-0",
    "1",
    "-1",
    "2",
    "3",
    "8",
    "25000",
    "0.5",
    "90",
    "-90",
    "1e300",
    "-1e300",
    "1e-320",
    "nan",
    "inf",
    "-inf",
    "abc",
    "",
    " ",
    "1:2:0.5",
    "2:1:0.5",
    "1:1:0",
    "0:1e9:1",
    "8,10,12",
    "4:14:1",
    "x.csv",
    "out",
    "out/",
    "-",
    "/dev/null",
    "/dev/zero",
    "/dev/full",
    ".",
    "/",
    "vehicle.toml",
    "on",
    "off",
    "json",
    "csv",
    "svg",
    "stl",
    "obj",
    "vtk",
    "all",
    "\u{feff}8",
    "8\u{0}",
    "\u{ff}",
];

fuzz_target!(|data: &[u8]| {
    let Some((&pick, mut rest)) = data.split_first() else {
        return;
    };
    let path = COMMANDS[usize::from(pick) % COMMANDS.len()];
    let mut cmd = ahv_cli::command();
    for name in path {
        let Some(sub) = cmd.find_subcommand(name).cloned() else {
            return;
        };
        cmd = sub;
    }
    let flags: Vec<_> = cmd
        .get_arguments()
        .filter(|a| !matches!(a.get_id().as_str(), "help" | "version"))
        .cloned()
        .collect();
    let mut args: Vec<String> = std::iter::once("ahv")
        .chain(path.iter().copied())
        .map(String::from)
        .collect();
    while let [f, v, tail @ ..] = rest {
        rest = tail;
        let Some(flag) = flags.get(usize::from(*f) % flags.len().max(1)) else {
            break;
        };
        let value = if *v < 200 {
            TOKENS[usize::from(*v) % TOKENS.len()].to_string()
        } else {
            // A raw value: the next `v − 200` bytes, lossily as UTF-8.
            let n = usize::from(*v - 200).min(rest.len());
            let (raw, tail) = rest.split_at(n);
            rest = tail;
            String::from_utf8_lossy(raw).into_owned()
        };
        match flag.get_long() {
            Some(long) if flag.get_action().takes_values() => {
                args.push(format!("--{long}"));
                args.push(value);
            }
            Some(long) => args.push(format!("--{long}")),
            None => args.push(value),
        }
        if args.len() > 24 {
            break;
        }
    }
    // The `vehicle.toml` token names a valid file, whatever an earlier run wrote over it.
    static VEHICLE: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    let vehicle =
        VEHICLE.get_or_init(|| ahv::description::Description::default_vehicle().to_toml());
    if std::fs::write("vehicle.toml", vehicle).is_err() {
        return;
    }
    let code = ahv_cli::run(&args);
    assert!(code == 0 || code == 2, "exit {code}: {args:?}");
});
