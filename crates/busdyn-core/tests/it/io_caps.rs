//! Issue 27: input caps hold while reading. A line longer than `MAX_LINE_BYTES` is refused as
//! it comes through, by the CSV and the ERD readers alike, from a reader that never ends (so a
//! test that passes cannot have read it whole); a line at the cap is read.

use std::io::{BufReader, Read};

use busdyn_core::io::{MAX_LINE_BYTES, read_column_from};
use busdyn_core::road::{profile_from_csv_reader, profile_from_reader};

/// `head`, then the byte `fill` for ever.
fn endless(head: &str, fill: u8) -> impl Read {
    std::io::Cursor::new(head.as_bytes().to_vec()).chain(std::io::repeat(fill))
}

#[test]
fn an_endless_csv_line_is_refused_at_the_line_cap() {
    // The example: `printf 'distance_m,elevation_m\n0,'; cat /dev/zero | tr '\0' 1`.
    let e = profile_from_csv_reader(endless("distance_m,elevation_m\n0,", b'1'), "road.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("road.csv") && e.contains(&format!("longer than {MAX_LINE_BYTES} bytes")),
        "{e}"
    );
    // A record column (metrics, validate) and the content-sniffing profile reader alike.
    let e = read_column_from(endless("a\n", b'7'), "rec.csv", "a")
        .unwrap_err()
        .to_string();
    assert!(e.contains("longer than"), "{e}");
    let r = BufReader::new(endless("distance_m,elevation_m\n", b'2'));
    let e = profile_from_reader(r, "p.csv").unwrap_err().to_string();
    assert!(e.contains("longer than"), "{e}");
}

#[test]
fn an_endless_erd_line_is_refused_with_its_line_number() {
    let e = busdyn_core::road::read_erd(BufReader::new(endless("ERDFILEV2.00\n", b'x')), "p.erd")
        .unwrap_err()
        .to_string();
    assert!(e.contains("p.erd:2") && e.contains("longer than"), "{e}");
}

#[test]
fn a_line_just_under_the_cap_is_read() {
    // A comment line of MAX_LINE_BYTES − 1 bytes plus its newline is within the cap.
    let long_comment = format!("#{}\n", "c".repeat(MAX_LINE_BYTES - 2));
    let text = format!("{long_comment}distance_m,elevation_m\n0,0\n1,0.5\n");
    let p = profile_from_csv_reader(text.as_bytes(), "ok.csv").unwrap();
    assert_eq!(p.distance_m, vec![0.0, 1.0]);
    assert_eq!(p.elevation_m, vec![0.0, 0.5]);
}

#[test]
fn echoed_text_is_cut_to_200_characters_with_the_rest_counted() {
    use busdyn_core::io::{MAX_ECHO_CHARS, echo};
    assert_eq!(MAX_ECHO_CHARS, 200);
    assert_eq!(echo("a,b,c"), "a,b,c");
    let exact = "x".repeat(200);
    assert_eq!(echo(&exact), exact);
    // Multi-byte characters are counted as characters, never split.
    let long = "é".repeat(250);
    let e = echo(&long);
    assert_eq!(e, format!("{}… (50 more characters)", "é".repeat(200)));
    // A 100 000-column CSV header: the message stays short.
    let header: Vec<String> = (0..100_000).map(|i| format!("c{i}")).collect();
    let text = format!("{}\n", header.join(","));
    let e = profile_from_csv_reader(text.as_bytes(), "wide.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.len() < 600 && e.contains("more characters)"),
        "{} bytes",
        e.len()
    );
}
