//! Where the examples write: CSV to `target/examples/`, SVG to `docs/img/` (both under the
//! workspace root), or both to the directory given as the first argument.
use std::path::PathBuf;

pub fn paths(name: &str) -> (PathBuf, PathBuf) {
    let root = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    let (csv_dir, svg_dir) = match std::env::args().nth(1) {
        Some(d) => (PathBuf::from(&d), PathBuf::from(d)),
        None => (root.join("target/examples"), root.join("docs/img")),
    };
    std::fs::create_dir_all(&csv_dir).expect("output directory");
    std::fs::create_dir_all(&svg_dir).expect("output directory");
    (
        csv_dir.join(format!("{name}.csv")),
        svg_dir.join(format!("{name}.svg")),
    )
}

/// Writes rows of numbers under `header` as CSV.
pub fn write_csv(path: &std::path::Path, header: &str, rows: &[Vec<f64>]) {
    let mut s = String::from(header);
    s.push('\n');
    for r in rows {
        let line: Vec<String> = r
            .iter()
            .map(|&x| dyngen_cli::simulate::csv_float(x))
            .collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    std::fs::write(path, s).expect("write CSV");
}
