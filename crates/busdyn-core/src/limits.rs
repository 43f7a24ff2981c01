//! Sizes checked before anything is allocated: a request that the machine cannot hold is an
//! error that states the limit and how to do the job another way, never an abort for lack of
//! memory (which in Python would kill the interpreter).

use crate::error::{BusdynError, Result};

/// Smallest step between neighbouring points of a road profile, m (1 µm): far below any
/// profiler's sampling interval (texture lasers sample at 0.1 mm and coarser); a smaller step
/// is a unit slip or corrupt data, which would surface later as an absurd sample rate.
pub const MIN_PROFILE_SPACING_M: f64 = 1e-6;

/// Largest sample interval of a uniformly sampled profile file (ERD), m (1 km): profilers
/// sample at millimetres to decimetres.
pub const MAX_PROFILE_SPACING_M: f64 = 1e3;

/// Memory busdyn may allocate for one result, bytes: half of what this process can really get
/// ([`memory_available`]), or 4 GiB where none of it can be read.
pub fn memory_budget_bytes() -> u64 {
    memory_available().map_or(4 << 30, |a| a.bytes / 2)
}

/// What this process can still allocate, and the limit that sets it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Available {
    /// Bytes.
    pub bytes: u64,
    /// Which limit is the smallest: `available memory`, `address-space limit (ulimit -v)`
    /// or `cgroup memory limit`.
    pub limit: &'static str,
}

/// The smallest of: the machine's available memory (Linux `MemAvailable`), the headroom under
/// the process's address-space limit (`RLIMIT_AS`, `ulimit -v`: the limit less the current
/// `VmSize`) and the headroom under its cgroup's memory limit (v2 `memory.max` less
/// `memory.current`, v1 `memory.limit_in_bytes` less `memory.usage_in_bytes`). `None` where
/// none can be read (not Linux).
pub fn memory_available() -> Option<Available> {
    [
        (meminfo_available(), "available memory"),
        (address_space_headroom(), "address-space limit (ulimit -v)"),
        (cgroup_headroom(), "cgroup memory limit"),
    ]
    .into_iter()
    .filter_map(|(b, limit)| b.map(|bytes| Available { bytes, limit }))
    .min_by_key(|a| a.bytes)
}

/// The number in kB on the line of `text` that starts with `key`, in bytes.
fn kib_field(text: &str, key: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with(key))?;
    let kib: u64 = line[key.len()..].split_whitespace().next()?.parse().ok()?;
    kib.checked_mul(1024)
}

fn meminfo_available() -> Option<u64> {
    kib_field(
        &std::fs::read_to_string("/proc/meminfo").ok()?,
        "MemAvailable:",
    )
}

fn address_space_headroom() -> Option<u64> {
    let limits = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = limits
        .lines()
        .find(|l| l.starts_with("Max address space"))?;
    // `Max address space  <soft>  <hard>  bytes`: the soft limit is the one enforced.
    let soft: u64 = line["Max address space".len()..]
        .split_whitespace()
        .next()?
        .parse()
        .ok()?; // `unlimited` parses as no limit
    let used = kib_field(
        &std::fs::read_to_string("/proc/self/status").ok()?,
        "VmSize:",
    )?;
    Some(soft.saturating_sub(used))
}

fn cgroup_headroom() -> Option<u64> {
    let read = |p: &str| -> Option<u64> { std::fs::read_to_string(p).ok()?.trim().parse().ok() };
    // The process's own cgroup (v2: the `0::` line), else the root of the mount.
    let own = std::fs::read_to_string("/proc/self/cgroup")
        .ok()
        .and_then(|t| {
            t.lines()
                .find_map(|l| l.strip_prefix("0::").map(|p| p.trim().to_string()))
        })
        .unwrap_or_default();
    for dir in [format!("/sys/fs/cgroup{own}"), "/sys/fs/cgroup".to_string()] {
        // `max` (no limit) does not parse.
        if let Some(max) = read(&format!("{dir}/memory.max")) {
            let current = read(&format!("{dir}/memory.current")).unwrap_or(0);
            return Some(max.saturating_sub(current));
        }
    }
    let max = read("/sys/fs/cgroup/memory/memory.limit_in_bytes")?;
    // v1 reports "no limit" as a huge number (about 2^63).
    if max >= 1 << 60 {
        return None;
    }
    let used = read("/sys/fs/cgroup/memory/memory.usage_in_bytes").unwrap_or(0);
    Some(max.saturating_sub(used))
}

/// An empty vector with room for `n` items, allocated fallibly: a failed allocation is an
/// error naming `what`, the size and `instead` (how to do it another way), never an abort.
pub fn try_with_capacity<T>(n: usize, what: &str, instead: &str) -> Result<Vec<T>> {
    let mut v = Vec::new();
    reserve_exact(&mut v, n, what, instead)?;
    Ok(v)
}

/// Make room for `extra` more items in `v`, fallibly (see [`try_with_capacity`]).
pub fn reserve_exact<T>(v: &mut Vec<T>, extra: usize, what: &str, instead: &str) -> Result<()> {
    let bytes = (v.len() as f64 + extra as f64) * std::mem::size_of::<T>() as f64;
    check_memory(what, bytes, instead)?;
    v.try_reserve_exact(extra)
        .map_err(|_| out_of_memory(what, bytes, instead))
}

/// Push `x` onto `v`, growing it fallibly (doubling; see [`try_with_capacity`]): for buffers
/// that grow row by row as an input is read.
#[inline]
pub fn push<T>(v: &mut Vec<T>, x: T, what: &str, instead: &str) -> Result<()> {
    if v.len() == v.capacity() {
        grow(v, what, instead)?;
    }
    v.push(x);
    Ok(())
}

#[cold]
fn grow<T>(v: &mut Vec<T>, what: &str, instead: &str) -> Result<()> {
    let extra = v.len().max(1024);
    reserve_exact(v, extra, what, instead)
}

/// The error for an allocation of `bytes` for `what` that the system refused.
fn out_of_memory(what: &str, bytes: f64, instead: &str) -> BusdynError {
    BusdynError::invalid(
        what,
        format!("{} needed", fmt_bytes(bytes)),
        format!("an allocation this process can get (the system refused it); {instead}"),
    )
}

/// Requests up to this size are never refused, bytes (64 MiB: a 7 s run needs 2.6 MB, a chunk
/// of a sweep 14 MB).
pub const ALWAYS_AFFORDABLE_BYTES: f64 = (64u64 << 20) as f64;

/// Check that `bytes` (computed in floating point so that no product can overflow) fit the
/// memory budget; `what` names the request and `instead` says how to do it another way.
pub fn check_memory(what: &str, bytes: f64, instead: &str) -> Result<()> {
    // Reading the limits costs some 50 µs, more than a short run from Python: a request
    // any machine that runs busdyn can hold needs no look.
    if bytes.is_finite() && (0.0..=ALWAYS_AFFORDABLE_BYTES).contains(&bytes) {
        return Ok(());
    }
    let avail = memory_available();
    let budget = avail.map_or(4u64 << 30, |a| a.bytes / 2) as f64;
    if bytes.is_finite() && bytes <= budget {
        return Ok(());
    }
    let why = avail.map_or("4 GiB where the limits cannot be read", |a| a.limit);
    Err(BusdynError::invalid(
        what,
        format!("{} needed", fmt_bytes(bytes)),
        format!(
            "at most {} (half of what this process can get; the smallest limit: {why}); \
             {instead}",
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

/// Highest sample rate of a signal, Hz (vibration records run at 0.1–50 kHz).
pub const MAX_SAMPLE_RATE_HZ: f64 = 1e7;

/// Refuse a sample rate that is not a finite number of hertz in (0, [`MAX_SAMPLE_RATE_HZ`]]
/// (the check every metric and every record reader applies), naming `what` it belongs to.
pub fn check_sample_rate(what: &str, fs_hz: f64) -> Result<()> {
    if !(fs_hz.is_finite() && fs_hz > 0.0 && fs_hz <= MAX_SAMPLE_RATE_HZ) {
        return Err(BusdynError::invalid(
            format!("sample rate fs_hz for {what}"),
            fs_hz,
            format!("a value in (0, {MAX_SAMPLE_RATE_HZ:e}] Hz"),
        ));
    }
    Ok(())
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

    #[cfg(target_os = "linux")]
    #[test]
    fn the_budget_is_within_the_machines_available_memory() {
        // Linux always has MemAvailable; the other limits can only lower it.
        let a = memory_available().expect("readable on Linux");
        assert!(a.bytes <= meminfo_available().unwrap(), "{a:?}");
        assert_eq!(memory_budget_bytes(), a.bytes / 2);
        assert!(kib_field("VmSize:\t  1234 kB\n", "VmSize:") == Some(1234 * 1024));
        assert_eq!(kib_field("Other: 1 kB", "VmSize:"), None);
    }

    #[test]
    fn buffers_grow_fallibly_and_refuse_what_no_process_can_hold() {
        let mut v: Vec<f64> = Vec::new();
        for i in 0..5000 {
            push(&mut v, i as f64, "test column", "less").unwrap();
        }
        assert_eq!(v.len(), 5000);
        assert_eq!(v[4999], 4999.0);
        // 2^61 f64 = 16 EiB: refused by the check, with the size and the way round, before
        // any allocation is tried.
        let e = try_with_capacity::<f64>(1 << 61, "test buffer", "try less")
            .unwrap_err()
            .to_string();
        assert!(e.contains("test buffer") && e.contains("EB needed"), "{e}");
        assert!(e.contains("try less"), "{e}");
        let e = out_of_memory("x", 2.4e9, "less").to_string();
        assert!(e.contains("2.4 GB needed") && e.contains("refused"), "{e}");
    }
}
