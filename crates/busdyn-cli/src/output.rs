//! Writing files without losing what was there: write to a temporary file, then rename.

use std::io::Write;
use std::path::Path;

use busdyn_core::{BusdynError, Result};

/// Write `bytes` to `path` via a temporary file in the same folder, so a failure leaves any
/// existing file untouched.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |e: std::io::Error| BusdynError::Io {
        action: "write".into(),
        file: path.display().to_string(),
        message: e.to_string(),
    };
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !dir.is_dir() {
        return Err(BusdynError::Io {
            action: "write".into(),
            file: path.display().to_string(),
            message: format!("folder {} does not exist", dir.display()),
        });
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.busdyn-tmp"));
    let mut f = std::fs::File::create(&tmp).map_err(io)?;
    f.write_all(bytes).map_err(io)?;
    f.sync_all().map_err(io)?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}

/// CSV text of named columns of equal length, after a `# comment` line (readers of busdyn's
/// CSV files skip `#` lines) that says where the numbers came from.
pub fn columns_csv(comment: &str, names: &[String], columns: &[&[f64]]) -> Vec<u8> {
    let mut buf = comment_line(comment);
    let mut w = csv::Writer::from_writer(std::mem::take(&mut buf));
    w.write_record(names).expect("in-memory write");
    let n = columns.first().map_or(0, |c| c.len());
    let mut row: Vec<String> = Vec::with_capacity(columns.len());
    for i in 0..n {
        row.clear();
        row.extend(columns.iter().map(|c| format!("{:e}", c[i])));
        w.write_record(&row).expect("in-memory write");
    }
    w.into_inner().expect("in-memory buffer")
}

/// `# text` lines, one per line of `text`.
pub fn comment_line(text: &str) -> Vec<u8> {
    text.lines()
        .map(|l| format!("# {l}\n"))
        .collect::<String>()
        .into_bytes()
}
