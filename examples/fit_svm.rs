//! One SVM fit on a LIBSVM file, timed: the fit of `cargo bench --bench
//! learn` as a process, for peak memory (`/usr/bin/time -v`) and for the
//! side-by-side table with `scripts/sklearn_bench.py episodes`.
//!
//! `cargo run --release --example fit_svm -- FILE.libsvm [C GAMMA [REPEATS]]`

fn main() -> lrc::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: fit_svm FILE.libsvm [C GAMMA [REPEATS]]");
        std::process::exit(2);
    };
    let number = |i: usize, default: f64| args.get(i).map_or(Ok(default), |s| s.parse::<f64>());
    let (Ok(c), Ok(gamma), Ok(repeats)) = (number(1, 1000.0), number(2, 0.05), number(3, 1.0))
    else {
        eprintln!("C, GAMMA and REPEATS are numbers");
        std::process::exit(2);
    };
    let source = lrc::io::read_source(std::path::Path::new(path))?;
    let data: Vec<_> = lrc::dataset::read_libsvm(&source)?
        .into_iter()
        .map(|(l, k)| (k, l))
        .collect();
    let params = lrc::learn::SvmParams::builder().c(c).gamma(gamma).build()?;
    let mut best = f64::INFINITY;
    let mut svs = 0;
    for _ in 0..(repeats as usize).max(1) {
        let t = std::time::Instant::now();
        let model = lrc::learn::fit_svm(&data, &params)?;
        best = best.min(t.elapsed().as_secs_f64());
        svs = model.support_vectors().len();
    }
    println!(
        "fit svm {:>6} samples {best:10.3} s   {svs} support vectors",
        data.len()
    );
    Ok(())
}
