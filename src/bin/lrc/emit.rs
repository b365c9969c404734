//! `lrc emit RULES.lr --rust [-o rules.rs]`, `lrc emit RULES.lr --c -o rules.c`:
//! a rule table as generated Rust or C.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use lrc::emit::c::{CSettings, CShape};
use lrc::emit::rust::{RustSettings, Shape};

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum ShapeArg {
    Tree,
    Chain,
    Lookup,
    Packed,
    Automaton,
    Sliced,
}

/// Generate code from a rule file (.lr): with --rust, a self-contained
/// Rust module (`decide` and a `Controller`) that links against
/// lrc-runtime alone, written with -o (its folder must exist), else
/// printed; with --c, a C99 source file and its header
/// (`lrc_label lrc_decide(uint64_t window)`), written with -o NAME.c and
/// NAME.h beside it.
#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("target").required(true).args(["rust", "c"])))]
pub struct Args {
    /// The rule file.
    pub file: PathBuf,
    /// Generate Rust.
    #[arg(long)]
    pub rust: bool,
    /// Generate C99 (needs -o NAME.c; the header NAME.h goes beside it).
    #[arg(long, requires = "output")]
    pub c: bool,
    /// The file to write (its folder must exist).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// The shape of `decide`: `chain`, one test per rule in table order
    /// (the default, the smallest); `lookup`, the rules as bit sets from
    /// one table per 8-bit chunk of the key (larger); `automaton`, a
    /// layered decision diagram with one table load per 8-bit chunk of the
    /// key and no branch (as fast as the lookup, for tables whose diagram has at
    /// most 512 states; a larger one is refused); `sliced`, the lookup's
    /// `decide` and a `decide_many` that decides batches of windows
    /// together, bit-sliced (the fastest per window, for a host deciding
    /// for many modules); with --rust also `tree`,
    /// a decision tree over the tested cells; with --c also `packed`, the
    /// rules as a byte string read by a loop (the smallest code, the
    /// slowest).
    #[arg(long, value_enum)]
    shape: Option<ShapeArg>,
    /// With --c, the prefix of every name the files define
    /// (`NAME_decide`, `NAME_label`, `NAME_STAY`, …), so that two tables
    /// link into one program (default `lrc`).
    #[arg(long, value_name = "NAME", requires = "c")]
    prefix: Option<String>,
    /// With --shape tree: the most cells tested on the way to a node
    /// before it tests its remaining rules in order (default: no limit).
    #[arg(long, value_name = "N")]
    max_depth: Option<usize>,
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    if args.c {
        return run_c(&args);
    }
    let shape =
        match args.shape {
            Some(ShapeArg::Tree) => Shape::Tree,
            Some(ShapeArg::Lookup) => Shape::Lookup,
            Some(ShapeArg::Automaton) => Shape::Automaton,
            Some(ShapeArg::Sliced) => Shape::Sliced,
            Some(ShapeArg::Chain) | None => Shape::Chain,
            Some(ShapeArg::Packed) => return Err(lrc::Error::usage(
                "--shape packed is for --c; the Rust shapes are chain, lookup, automaton and tree",
            )),
        };
    let mut settings = RustSettings::builder().shape(shape);
    if let Some(depth) = args.max_depth {
        if shape != Shape::Tree {
            return Err(lrc::Error::usage("--max-depth needs --shape tree"));
        }
        settings = settings.max_depth(depth);
    }
    let settings = settings.build()?;
    if let Some(out) = &args.output {
        lrc::io::check_output_folder(out)?;
    }
    let source = lrc::io::read_source(&args.file)?;
    let table = lrc::rules::parse(&source)?;
    let code = lrc::emit::rust::generate(&table, &source.path, &settings)?;
    match &args.output {
        Some(out) => lrc::io::write_atomic(out, code.as_bytes())?,
        None => {
            let _ = std::io::stdout().lock().write_all(code.as_bytes());
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// `--c`: both files checked before anything is read, written after
/// everything is generated.
fn run_c(args: &Args) -> lrc::Result<ExitCode> {
    if args.max_depth.is_some() || args.shape == Some(ShapeArg::Tree) {
        return Err(lrc::Error::usage(
            "--shape tree and --max-depth are for --rust; the C shapes are chain, lookup, packed, automaton and sliced",
        ));
    }
    let shape = match args.shape {
        Some(ShapeArg::Lookup) => CShape::Lookup,
        Some(ShapeArg::Packed) => CShape::Packed,
        Some(ShapeArg::Automaton) => CShape::Automaton,
        Some(ShapeArg::Sliced) => CShape::Sliced,
        _ => CShape::Chain,
    };
    let mut settings = CSettings::builder().shape(shape);
    if let Some(prefix) = &args.prefix {
        settings = settings.prefix(prefix.as_str());
    }
    let settings = settings
        .build()
        .map_err(|e| lrc::Error::usage(format!("--prefix: {e}")))?;
    let out = args
        .output
        .as_ref()
        .ok_or_else(|| lrc::Error::usage("--c needs -o NAME.c"))?;
    lrc::emit::c::header_path(out)?;
    lrc::io::check_output_folder(out)?;
    let source = lrc::io::read_source(&args.file)?;
    let table = lrc::rules::parse(&source)?;
    write_c_with(&table, &source.path, out, &settings)?;
    Ok(ExitCode::SUCCESS)
}

/// Writes `table` as C to `out` (NAME.c) and its header beside it, the
/// header first (the source includes it). Shared with `lrc compile`.
pub fn write_c(table: &lrc::rules::Table, origin: &str, out: &std::path::Path) -> lrc::Result<()> {
    write_c_with(table, origin, out, &CSettings::default())
}

fn write_c_with(
    table: &lrc::rules::Table,
    origin: &str,
    out: &std::path::Path,
    settings: &CSettings,
) -> lrc::Result<()> {
    let (header_path, header_name) = lrc::emit::c::header_path(out)?;
    let code = lrc::emit::c::generate_with(table, origin, &header_name, settings)?;
    lrc::io::write_atomic(&header_path, code.header.as_bytes())?;
    lrc::io::write_atomic(out, code.source.as_bytes())
}
