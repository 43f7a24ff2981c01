//! Sizes checked before anything is allocated: a request that the machine cannot hold is an
//! error that states the limit and how to do the job another way, never an abort for lack of
//! memory (which in Python would kill the interpreter).

use crate::error::{BusdynError, Result};

/// Memory busdyn may allocate for one result, bytes: half of what the machine has available
/// when the call is made (Linux `MemAvailable`), or 4 GiB where that cannot be read.
pub fn memory_budget_bytes() -> u64 {
    available_memory_bytes().map_or(4 << 30, |b| b / 2)
}

fn available_memory_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}

/// Requests up to this size are never refused, bytes (64 MiB: a 7 s run needs 2.6 MB, a chunk
/// of a sweep 14 MB).
pub const ALWAYS_AFFORDABLE_BYTES: f64 = (64u64 << 20) as f64;

/// Check that `bytes` (computed in floating point so that no product can overflow) fit the
/// memory budget; `what` names the request and `instead` says how to do it another way.
pub fn check_memory(what: &str, bytes: f64, instead: &str) -> Result<()> {
    // Reading /proc/meminfo costs about 17 µs, a third of a short run from Python: a request
    // any machine that runs busdyn can hold needs no look.
    if bytes.is_finite() && (0.0..=ALWAYS_AFFORDABLE_BYTES).contains(&bytes) {
        return Ok(());
    }
    let budget = memory_budget_bytes() as f64;
    if bytes.is_finite() && bytes <= budget {
        return Ok(());
    }
    Err(BusdynError::invalid(
        what,
        format!("{} needed", fmt_bytes(bytes)),
        format!(
            "at most {} (half the memory this machine has available); {instead}",
            fmt_bytes(budget)
        ),
    ))
}

/// Bytes in human units (`2.4 GB`).
pub fn fmt_bytes(b: f64) -> String {
    if !b.is_finite() {
        return "unbounded memory".into();
    }
    let units = ["B", "kB", "MB", "GB", "TB", "PB", "EB"];
    let mut v = b;
    let mut i = 0;
    while v >= 1000.0 && i + 1 < units.len() {
        v /= 1000.0;
        i += 1;
    }
    if v >= 1000.0 {
        return format!("{b:.1e} B");
    }
    format!("{v:.1} {}", units[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bytes_print_in_human_units() {
        assert_eq!(fmt_bytes(512.0), "512.0 B");
        assert_eq!(fmt_bytes(2.4e9), "2.4 GB");
        assert_eq!(fmt_bytes(f64::INFINITY), "unbounded memory");
    }

    #[test]
    fn an_impossible_request_names_the_budget() {
        let e = check_memory("run", 1e30, "try less")
            .unwrap_err()
            .to_string();
        assert!(e.contains("1000000.0 EB") || e.contains("e30"), "{e}");
        assert!(e.contains("try less"), "{e}");
        check_memory("run", 1e3, "").unwrap();
        check_memory("run", ALWAYS_AFFORDABLE_BYTES, "").unwrap();
        assert!(check_memory("run", f64::NAN, "").is_err());
    }
}
