//! The one file path of busdyn: reads refuse folders, devices and oversized inputs; writes go
//! through a temporary file so a failure never truncates or destroys the good file, follow
//! symbolic links, keep permissions and write into devices instead of replacing them.

use std::io::Write;
use std::path::Path;

use busdyn_core::BusdynError;
use busdyn_core::io::{check_distinct_outputs, read_bytes, read_text, write_bytes, write_file};

fn tmpdir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn reads_refuse_folders_devices_and_large_inputs() {
    let d = tmpdir();
    let e = read_text(d.path()).unwrap_err().to_string();
    assert!(e.contains("is a folder"), "{e}");
    let e = read_text(Path::new("/dev/zero")).unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
    let f = d.path().join("big.csv");
    std::fs::write(&f, vec![b'1'; 2000]).unwrap();
    let e = read_bytes(&f, 1000).unwrap_err().to_string();
    assert!(e.contains("2000 bytes") && e.contains("1000"), "{e}");
    let missing = read_text(&d.path().join("nope.csv")).unwrap_err();
    assert!(
        matches!(
            missing,
            BusdynError::Io {
                kind: std::io::ErrorKind::NotFound,
                ..
            }
        ),
        "{missing}"
    );
    let bin = d.path().join("bin.csv");
    std::fs::write(&bin, b"a,b\n1,2\n\xff\xfe").unwrap();
    let e = read_text(&bin).unwrap_err().to_string();
    assert!(e.contains("bin.csv:3") && e.contains("UTF-8"), "{e}");
}

#[cfg(unix)]
#[test]
fn a_pipe_is_read_up_to_the_limit() {
    let d = tmpdir();
    let fifo = d.path().join("fifo");
    let ok = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        return; // no mkfifo on this machine
    }
    let writer = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut f = std::fs::OpenOptions::new().write(true).open(fifo).unwrap();
            // An endless stream: stops when the reader goes away.
            let chunk = vec![b'0'; 4096];
            while f.write_all(&chunk).is_ok() {}
        })
    };
    let e = read_bytes(&fifo, 100_000).unwrap_err().to_string();
    assert!(e.contains("more than the 100000 bytes"), "{e}");
    writer.join().unwrap();
}

#[test]
fn a_failed_write_keeps_the_old_file_and_leaves_no_temporary() {
    let d = tmpdir();
    let f = d.path().join("out.csv");
    std::fs::write(&f, "good\n").unwrap();
    let e = write_file(&f, |w| {
        w.write_all(b"half a fi").unwrap();
        Err(BusdynError::signal("test", "failed half-way"))
    })
    .unwrap_err();
    assert!(e.to_string().contains("failed half-way"));
    assert_eq!(std::fs::read_to_string(&f).unwrap(), "good\n");
    let left: Vec<_> = std::fs::read_dir(d.path()).unwrap().collect();
    assert_eq!(left.len(), 1, "temporary file left behind");
    write_bytes(&f, b"new\n").unwrap();
    assert_eq!(std::fs::read_to_string(&f).unwrap(), "new\n");
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_device_is_a_clean_error() {
    // /dev/full accepts the open and fails every write with ENOSPC.
    let e = write_bytes(Path::new("/dev/full"), &vec![0u8; 1 << 16]).unwrap_err();
    assert!(e.to_string().contains("/dev/full"), "{e}");
}

#[cfg(unix)]
#[test]
fn writes_follow_symlinks_keep_permissions_and_use_devices() {
    use std::os::unix::fs::PermissionsExt;
    let d = tmpdir();
    let target = d.path().join("real.csv");
    std::fs::write(&target, "old").unwrap();
    std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o640)).unwrap();
    let link = d.path().join("link.csv");
    std::os::unix::fs::symlink("real.csv", &link).unwrap();
    write_bytes(&link, b"new").unwrap();
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
    let mode = std::fs::metadata(&target).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o640);
    // A new file gets the usual permissions, not a temporary file's private 0600.
    let fresh = d.path().join("fresh.csv");
    write_bytes(&fresh, b"x").unwrap();
    let mode = std::fs::metadata(&fresh).unwrap().permissions().mode() & 0o777;
    assert_ne!(mode, 0o600);
    assert!(mode & 0o600 == 0o600);
    // A device is written into, not replaced.
    write_bytes(Path::new("/dev/null"), b"discarded").unwrap();
    assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
}

#[test]
fn writes_into_a_missing_folder_or_onto_a_folder_are_errors() {
    let d = tmpdir();
    let e = write_bytes(&d.path().join("no/such/dir/x.csv"), b"x").unwrap_err();
    assert!(e.to_string().contains("does not exist"), "{e}");
    let e = write_bytes(d.path(), b"x").unwrap_err();
    assert!(e.to_string().contains("is a folder"), "{e}");
}

#[test]
fn two_outputs_with_one_path_are_refused() {
    let d = tmpdir();
    let a = d.path().join("a.csv");
    let same = d.path().join(".").join("a.csv");
    let e = check_distinct_outputs(&[("--out", &a), ("--psd", &same)])
        .unwrap_err()
        .to_string();
    assert!(e.contains("--out and --psd"), "{e}");
    check_distinct_outputs(&[("--out", &a), ("--psd", &d.path().join("b.csv"))]).unwrap();
    // Devices may take several outputs.
    check_distinct_outputs(&[
        ("--out", Path::new("/dev/null")),
        ("--psd", Path::new("/dev/null")),
    ])
    .unwrap();
}

#[test]
fn profiles_are_written_as_erd_or_csv_by_the_file_name() {
    use busdyn_core::road::{Iso8608, Profile, RoadClass};
    use busdyn_core::road::{ProfileFormat, write_profile};
    let d = tmpdir();
    let p = Iso8608::class(RoadClass::B, 100.0, 0.1, 4)
        .two_tracks(1.9)
        .generate()
        .unwrap();
    for (name, format, head) in [
        ("r.erd", ProfileFormat::Erd, "ERDFILEV2.00"),
        ("R.ERD", ProfileFormat::Erd, "ERDFILEV2.00"),
        ("r.csv", ProfileFormat::Csv, "# generated"),
        ("r", ProfileFormat::Csv, "# generated"),
    ] {
        let path = d.path().join(name);
        assert_eq!(write_profile(&path, &p, "generated").unwrap(), format);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with(head), "{name}: {}", &text[..40]);
        let back = Profile::from_path(&path).unwrap();
        // ERD stores the shortest exact decimal, CSV 1e-12 m: both keep the tracks.
        let (l, r) = back.tracks_m.as_ref().unwrap();
        let (l0, r0) = p.tracks_m.as_ref().unwrap();
        for i in 0..l.len() {
            assert!((l[i] - l0[i]).abs() <= 1e-12 && (r[i] - r0[i]).abs() <= 1e-12);
        }
        if format == ProfileFormat::Erd {
            assert_eq!(back.tracks_m, p.tracks_m);
            assert!(text.contains("TITLE   generated"));
        }
    }
    // ERD has no distance column: an unevenly spaced profile is refused and nothing written.
    let uneven = Profile::new(vec![0.0, 1.0, 3.0], vec![0.0; 3], "uneven").unwrap();
    let path = d.path().join("u.erd");
    let e = write_profile(&path, &uneven, "").unwrap_err().to_string();
    assert!(
        e.contains("non-uniform point spacing") && e.contains("resample"),
        "{e}"
    );
    assert!(!path.exists());
}
