//! `lrc train <inputs…> --model svm|rls [--c X --gamma Y --lambda Z]
//! [--c-grid LO..HI:N --gamma-grid LO..HI:N --lambda-grid LO..HI:N]
//! [--folds K] [--heatmap loocv.svg] [--json] -o model.json`: choose
//! parameters by LOOCV (or, with `--folds`, k-fold cross-validation,
//! recorded in the model file's provenance) over a grid, fit the chosen
//! point, write the model file.
//!
//! A fixed parameter (`--c 1000`) is a grid of one value, so the LOOCV
//! table is printed whatever is given, unless every parameter is fixed and
//! `--no-loo` says to fit without it, or the model is RLS beyond its
//! leave-one-out limit (its fit at fixed λ and γ needs none and goes to
//! `lrc::learn::rls::FIT_LIMIT`).

use std::path::PathBuf;
use std::process::ExitCode;

use lrc::learn::{
    Grid, GridSettings, ModelKind, Spacing, Validation, C_RANGE, GAMMA_RANGE, LAMBDA_RANGE,
};

#[derive(clap::Args)]
pub struct Args {
    /// `.demo` files or folders holding them; `.libsvm` files are read as
    /// training sets (as `lrc samples --format libsvm` writes them).
    #[arg(required = true)]
    inputs: Vec<PathBuf>,
    /// The classifier.
    #[arg(long, value_enum, default_value = "svm")]
    model: crate::flags::Model,
    /// A fixed C (SVM), instead of --c-grid.
    #[arg(long, conflicts_with = "c_grid")]
    c: Option<f64>,
    /// A fixed gamma, instead of --gamma-grid.
    #[arg(long, conflicts_with = "gamma_grid")]
    gamma: Option<f64>,
    /// A fixed lambda (RLS), instead of --lambda-grid.
    #[arg(long, conflicts_with = "lambda_grid")]
    lambda: Option<f64>,
    /// The C grid, geometric [default: 1000..60000:10].
    #[arg(long, value_name = "LO..HI:N")]
    c_grid: Option<String>,
    /// The gamma grid, linear [default: 0.01..0.2:10].
    #[arg(long, value_name = "LO..HI:N")]
    gamma_grid: Option<String>,
    /// The lambda grid, geometric [default: 1e-5..0.1:10].
    #[arg(long, value_name = "LO..HI:N")]
    lambda_grid: Option<String>,
    /// K-fold cross-validation (SVM) instead of leave-one-out, for large
    /// sets: folds of consecutive samples.
    #[arg(long, value_name = "K")]
    folds: Option<usize>,
    /// Draw the LOOCV heatmap here (SVG).
    #[arg(long)]
    heatmap: Option<PathBuf>,
    /// Fit at the fixed parameters (--c and --gamma, or --lambda and
    /// --gamma) without counting cross-validation errors.
    #[arg(long, conflicts_with_all = ["folds", "heatmap"])]
    no_loo: bool,
    /// Print the grid as JSON instead of the table.
    #[arg(long)]
    json: bool,
    /// The model file to write.
    #[arg(short, long)]
    output: PathBuf,
}

/// `--FLAG V` or `--FLAG-grid LO..HI:N` as a grid; every value must lie in
/// `range` (`lrc::learn::C_RANGE` and the others), where the solvers work.
fn grid(
    fixed: Option<f64>,
    text: &Option<String>,
    spacing: Spacing,
    flag: &str,
    range: &std::ops::RangeInclusive<f64>,
) -> lrc::Result<Option<Grid>> {
    match (fixed, text) {
        (Some(v), _) => {
            lrc::learn::check_range(flag, v, range)?;
            Grid::single(v, spacing).map(Some)
        }
        (None, Some(t)) => {
            let what = format!("{flag}-grid");
            let g = Grid::parse(t, spacing, &what)?;
            // The ends are LO and HI exactly, and every value lies between.
            let values = g.values();
            for v in [values[0], values[values.len() - 1]] {
                lrc::learn::check_range(&format!("every value of {what}"), v, range)?;
            }
            Ok(Some(g))
        }
        (None, None) => Ok(None),
    }
}

pub fn run(args: Args) -> lrc::Result<ExitCode> {
    let kind = args.model.kind();
    let misplaced = match kind {
        ModelKind::Svm if args.lambda.is_some() || args.lambda_grid.is_some() => {
            Some("--lambda and --lambda-grid are for --model rls")
        }
        ModelKind::Rls if args.c.is_some() || args.c_grid.is_some() => {
            Some("--c and --c-grid are for --model svm")
        }
        _ => None,
    };
    if let Some(m) = misplaced {
        return Err(lrc::Error::usage(m));
    }
    let mut settings = GridSettings::builder(kind);
    if let Some(g) = grid(args.c, &args.c_grid, Spacing::Geometric, "--c", &C_RANGE)? {
        settings = settings.c(g);
    }
    if let Some(g) = grid(
        args.gamma,
        &args.gamma_grid,
        Spacing::Linear,
        "--gamma",
        &GAMMA_RANGE,
    )? {
        settings = settings.gamma(g);
    }
    if let Some(g) = grid(
        args.lambda,
        &args.lambda_grid,
        Spacing::Geometric,
        "--lambda",
        &LAMBDA_RANGE,
    )? {
        settings = settings.lambda(g);
    }
    let validation = args
        .folds
        .map_or(Validation::LeaveOneOut, Validation::KFold);
    let settings = settings.validation(validation).build();
    let (data, mut provenance) = super::learn_input::training_data(&args.inputs)?;
    if let Validation::KFold(_) = validation {
        provenance.validation = Some(validation.name());
    }
    let fixed = lrc::learn::fixed_params(&settings)?;
    if args.no_loo && fixed.is_none() {
        return Err(lrc::Error::usage(
            "--no-loo needs every parameter fixed (--c and --gamma, or --lambda and --gamma): a grid is searched by cross-validation",
        ));
    }
    let beyond_rls_loo =
        kind == ModelKind::Rls && data.len() > lrc::learn::rls::LOO_LIMIT && args.heatmap.is_none();
    if let Some(params) = fixed.filter(|_| args.no_loo || beyond_rls_loo) {
        let model = lrc::learn::fit(&data, &params)?.with_provenance(provenance);
        lrc::io::write_atomic(&args.output, model.to_json().as_bytes())?;
        if args.json {
            out!("{}", lrc::learn::fixed_json(&params, data.len()));
        } else {
            let why = if args.no_loo {
                "--no-loo".to_string()
            } else {
                format!(
                    "{} samples are beyond the RLS leave-one-out's {}, and the fit needs none",
                    data.len(),
                    lrc::learn::rls::LOO_LIMIT
                )
            };
            out!("{}", lrc::render::loocv::fixed_text(&params, &why));
            out!("{}", model.summary());
            outln!("wrote {}", args.output.display());
        }
        return Ok(ExitCode::SUCCESS);
    }
    let (report, model) = lrc::learn::train(&data, &settings, &crate::bars::Bars::from_env())?;
    let model = model.with_provenance(provenance);
    if let Some(path) = &args.heatmap {
        lrc::io::write_atomic(path, lrc::learn::heatmap_svg(&report).as_bytes())?;
    }
    lrc::io::write_atomic(&args.output, model.to_json().as_bytes())?;
    if args.json {
        out!("{}", report.to_json());
    } else {
        out!("{}", lrc::render::loocv::grid_table(&report));
        out!("{}", model.summary());
        outln!("wrote {}", args.output.display());
    }
    Ok(ExitCode::SUCCESS)
}
